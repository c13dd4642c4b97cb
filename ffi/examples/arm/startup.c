/* Start-up for QEMU's mps2-an386 board (Cortex-M4F) with newlib's semihosting library
 * (librdimon): the vector table, the FPU switched on, .data copied and .bss zeroed, then
 * main, whose return value becomes QEMU's exit status through semihosting. */
#include <stdint.h>
#include <stdlib.h>

extern int main(void);
extern void initialise_monitor_handles(void);

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;

void Reset_Handler(void);
void Fault_Handler(void);

/* The initial stack pointer and the handlers the core looks up at reset and on faults. */
__attribute__((section(".isr_vector"), used)) static void (*const vectors[])(void) = {
    (void (*)(void))(&_estack), Reset_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler,              Fault_Handler, Fault_Handler,
};

void Reset_Handler(void) {
    /* CP10 and CP11 full access: the hard-float code (ours and the library's) needs the FPU. */
    volatile uint32_t *const cpacr = (volatile uint32_t *)0xE000ED88u;
    *cpacr |= 0xFu << 20;
    __asm volatile("dsb\n\tisb");
    for (uint32_t *src = &_sidata, *dst = &_sdata; dst < &_edata;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0;
    }
    initialise_monitor_handles();
    exit(main());
}

/* A fault (none is expected) ends the emulation with a failure. */
void Fault_Handler(void) { exit(99); }

/* newlib's exit runs __libc_fini_array, which calls _fini; with no C++ static objects and
 * -nostartfiles there is nothing to do. */
void _init(void) {}
void _fini(void) {}
