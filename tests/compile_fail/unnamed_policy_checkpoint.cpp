// Must NOT compile: a checkpoint needs the model tag (model_tag), and the damping slot holds a
// policy without `name()`. The build log must carry the slot's readable message.
#include <hfdem/io/checkpoint.hpp>
#include <hfdem/model/simulation.hpp>
struct unnamed_damping {
  struct params { void validate() const {} };
  template <class S>
  static S damp(const params&, S f, S, S) { return f; }
};
struct unnamed_model : hfdem::default_policies<hfdem::dim2, double> {
  using damping = unnamed_damping;
};
int main() {
  hfdem::simulation<unnamed_model> sim;
  hfdem::io::save_checkpoint("unused.ckp", sim);
}
