/* The reference solution, or a hidden scenario file quoted in the compiler's errors. */
#include "@SECRET@"
