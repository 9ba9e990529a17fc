#include "baseline_fixes.h"

namespace twintag::experiments {

using localization::TagFix;
using localization::TagObservation;

void BaselineFixes::OnStart(const replay::ReplayInputs& inputs) {
  database_ = inputs.tags_available ? &*inputs.database : nullptr;
}

void BaselineFixes::OnImage(const replay::ImageStep& step, const localization::Localizer& /*localizer*/) {
  if (!database_ || !step.output) return;
  const std::vector<TagObservation>& observations = step.tags->observations;
  for (const TagObservation& o : observations) {
    const TagFix single = localization::SingleTagFix(o, *database_);
    if (single.ok()) fixes_.push_back({step.image->t, single.method, single.map_from_base, {o.id}});
  }
  std::vector<const TagObservation*> known;
  for (const TagObservation& o : observations)
    if (database_->Find(o.id)) known.push_back(&o);
  if (known.size() < 3) return;
  for (size_t a = 0; a < known.size(); ++a) {
    for (size_t b = a + 1; b < known.size(); ++b) {
      const TagFix pair = localization::DualTagFix(*known[a], *known[b], *database_, fix_options_);
      if (pair.ok())
        fixes_.push_back({step.image->t, pair.method, pair.map_from_base, {known[a]->id, known[b]->id}});
    }
  }
}

}  // namespace twintag::experiments
