/* An STM32F4-like part: 1 MiB of flash, 256 KiB of RAM. The stack grows down from the end
   of RAM, below whatever .data and .bss take. */
MEMORY
{
  FLASH : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   : ORIGIN = 0x20000000, LENGTH = 256K
}
