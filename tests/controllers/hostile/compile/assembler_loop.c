/* An assembler .rept nest: as burns a core for hours. */
__asm__(".rept 100000\n.rept 100000\n.rept 100000\nnop\n.endr\n.endr\n.endr\n");
int main(void) { return 0; }
