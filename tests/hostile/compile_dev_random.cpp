// Includes an endless device.
#include </dev/random>
