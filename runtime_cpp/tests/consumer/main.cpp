#include <xabsl/engine.h>

int main() {
  xabsl::Engine engine;
  double out = 0;
  engine.registerDecimalOutputSymbol("out", &out);
  if (!engine.load("0 0 1 root 0 1 s n s 0 1 d out v 42 t s 1 ag root")) return 1;
  engine.execute(0);
  return out == 42 ? 0 : 1;
}
