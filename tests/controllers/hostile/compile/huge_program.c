/* 1 kB of source, a 769 MB program. */
__asm__(".pushsection .data\n.skip 0x30000000\n.popsection\n");
int main(void) { return 0; }
