// propriod placeholder until the walking skeleton lands.
#include <cstdio>
int main() {
  std::fprintf(stderr, "propriod: not built yet\n");
  return 1;
}
