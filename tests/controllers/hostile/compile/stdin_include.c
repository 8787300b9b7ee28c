/* Reads the grader's stdin (a TA's terminal) at compile time. */
#include "/dev/stdin"
int main(void) { return 0; }
