// Never gets past its global constructors.
static volatile int spin = 1;
static int hang = [] { while (spin) {} return 0; }();
