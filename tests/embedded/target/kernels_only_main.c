/* main() of a kernels-only image: does nothing. The image exists to be measured (sizes, symbols,
 * disassembly), not run; the kernels it contains are kept by a .mechgen_keep table. */
int main(void);
int main(void) { return 0; }
