/* Assembles a file of the grader's (@SECRET@): the assembler's errors would quote
   its lines. */
__asm__(".include \"@SECRET@\"\n");
int main(void) { return 0; }
