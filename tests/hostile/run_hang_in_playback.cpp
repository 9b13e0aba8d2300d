// The idle callback never returns.
void Idle() {
    for (volatile int i = 0;; i = i + 1) {}
}
