// Includes itself, twice at every level: exponential.
#include __FILE__
#include __FILE__
