// A downstream program: two discs collide with the installed headers; prints "rebound ok"
// when the rebound speed equals the impact speed.
#include <hfdem/model/simulation.hpp>
#include <hfdem/search/brute_force.hpp>
#include <cmath>
#include <cstdio>

struct model : hfdem::default_policies<hfdem::dim2, double> {
  using damping = hfdem::integrate::no_damping;
  using timestep = hfdem::integrate::fixed_timestep;
  using search = hfdem::search::brute_force<hfdem::dim2, double>;
};

int main() {
  hfdem::simulation<model> sim;
  sim.settings.contact.contact = {.emod = 1e9, .kratio = 1.5};
  sim.settings.timestep.dt = 1e-7;
  sim.particles.add({0.0, 0.0}, 1e-3, 2650);
  sim.particles.add({2.001e-3, 0.0}, 1e-3, 2650);
  sim.particles.velocity[0] = {0.01, 0.0};
  sim.particles.velocity[1] = {-0.01, 0.0};
  sim.run(20000);
  const double v = sim.particles.velocity[1].x();
  std::printf("%s v=%g\n", std::abs(v - 0.01) < 1e-5 ? "rebound ok" : "rebound WRONG", v);
  return 0;
}
