/* QEMU's mps2-an386 board (Cortex-M4F): code in SSRAM1 at address 0, where the core finds
   its vector table at reset, and data in SSRAM2/3 at 0x20000000. RAM is kept at the real
   part's 256 KiB (memory/stm32f4.x), so that a run that fits here fits there. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4096K
  RAM   : ORIGIN = 0x20000000, LENGTH = 256K
}
