// xabsl-run: the trace driver of docs/engine-trace.md.
#include <iostream>
#include <string>
#include <vector>

#include "xabsl/trace.h"

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  std::vector<std::string> args(argv + 1, argv + argc);
  return xabsl::trace::runDriver(args, std::cout, std::cerr);
}
