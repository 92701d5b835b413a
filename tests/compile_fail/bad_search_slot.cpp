// Must NOT compile: the search slot holds a type that is no NeighborSearch. The build log must
// carry the slot's readable message (STYLE C3).
#include <hfdem/model/simulation.hpp>
struct not_a_search { struct params { void validate() const {} }; };
struct bad_model : hfdem::default_policies<hfdem::dim2, double> {
  using search = not_a_search;
};
int main() { hfdem::simulation<bad_model> sim; (void)sim; }
