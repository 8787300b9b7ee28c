/* An endless file: cc1 grows until the machine has no memory left. */
#include "/dev/zero"
int main(void) { return 0; }
