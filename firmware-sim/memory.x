/* QEMU -machine mps2-an386 (ARM MPS2 FPGA image AN386, Cortex-M4F):
 *   0x0000_0000 .. 0x003f_ffff  ZBT SSRAM1, 4 MiB: code (stands in for flash)
 *   0x2000_0000 .. 0x203f_ffff  ZBT SSRAM2 and 3, 4 MiB: data
 * A real board replaces these two lines with its own flash and SRAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
