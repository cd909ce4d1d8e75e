// tools/bench/ab_steps: one tree's Simulation behind C functions, built once per slot with
// -Dshearcell=shearcell_a (or _b) and -DTAG=a (or b).
#include "simulation.hpp"
#include "state_hash.hpp"
#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
extern "C" void* CAT(TAG, _make)(const void* m, const void* p, const void* w, const void* s) {
  using namespace shearcell;
  return new Simulation(*static_cast<const Model*>(m), *static_cast<const DiskProperties*>(p),
                        *static_cast<const WallGeometry*>(w), *static_cast<const State*>(s));
}
extern "C" void CAT(TAG, _advance)(void* sim, unsigned long n) {
  static_cast<shearcell::Simulation*>(sim)->advance(n);
}
extern "C" unsigned long CAT(TAG, _hash)(void* sim) {
  auto* s = static_cast<shearcell::Simulation*>(sim);
  return shearcell::state_hash(s->state(), s->properties());
}
