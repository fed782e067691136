// No cohesion: contacts only push.
#include "talus/dem/contact_model.hpp"

namespace talus::dem {
namespace {
class NoCohesion final : public CohesionModel {
 public:
  void compute(ContactBatch &) const override {}
  bool adds_force() const override { return false; }
};
}  // namespace
std::unique_ptr<CohesionModel> make_cohesion_none() { return std::make_unique<NoCohesion>(); }
}  // namespace talus::dem
