#include "validation/hit_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "validation/exact_reference.h"

namespace penumbra::cuda {

std::string HitComparison::summary() const {
  char text[320];
  std::snprintf(text, sizeof(text),
                "%zu rays: %.5f%% identical, %zu ties, %zu mismatches (reference farther %zu, candidate farther %zu), "
                "same-id t err %.2e",
                rays, 100.0 * sameFraction(), ties, mismatches, referenceFarther, candidateFarther,
                largestSameTriangleDistanceError);
  if (!arbitrated) return text;
  char more[200];
  std::snprintf(more, sizeof(more),
                "; in double precision: %zu reference errors, %zu rounding ties, %zu candidate errors, %zu undecided",
                referenceErrors, roundingTies, candidateErrors, undecided);
  return std::string(text) + more;
}

namespace {

enum class Agreement { Same, Tie, Mismatch };

Agreement agreement(const ReferenceHit& reference, const GpuHit& hit) {
  const bool refHit = reference.triangle != kNoReferenceHit, gotHit = hit.triangle != GpuHit::kNoHit;
  if (!refHit && !gotHit) return Agreement::Same;
  if (refHit && gotHit && reference.triangle == hit.triangle) return Agreement::Same;
  const double scale = std::max(std::fabs(double(reference.t)), std::fabs(double(hit.t)));
  if (refHit && gotHit && std::fabs(double(reference.t) - double(hit.t)) <= kTieRelativeDistance * scale)
    return Agreement::Tie;
  return Agreement::Mismatch;
}

}  // namespace

std::vector<ReferenceHit> asReferenceHits(const std::vector<GpuHit>& hits) {
  std::vector<ReferenceHit> reference(hits.size());
  for (std::size_t i = 0; i < hits.size(); ++i) reference[i] = {hits[i].t, hits[i].triangle};
  return reference;
}

HitComparison compareClosestHits(const std::vector<ReferenceHit>& reference, const std::vector<GpuHit>& hits) {
  HitComparison c;
  c.rays = std::min(reference.size(), hits.size());
  c.mismatches = std::max(reference.size(), hits.size()) - c.rays;
  for (std::size_t i = 0; i < c.rays; ++i) {
    switch (agreement(reference[i], hits[i])) {
      case Agreement::Same:
        ++c.sameTriangle;
        if (hits[i].triangle != GpuHit::kNoHit) {
          const double scale = std::max(std::fabs(double(reference[i].t)), std::fabs(double(hits[i].t)));
          if (scale > 0.0)
            c.largestSameTriangleDistanceError = std::max(
                c.largestSameTriangleDistanceError, std::fabs(double(reference[i].t) - double(hits[i].t)) / scale);
        }
        break;
      case Agreement::Tie:
        ++c.ties;
        break;
      case Agreement::Mismatch: {
        if (c.mismatches == 0) c.firstMismatch = i;
        ++c.mismatches;
        const float refT = reference[i].triangle != kNoReferenceHit ? reference[i].t : kInfinity;
        const float gotT = hits[i].triangle != GpuHit::kNoHit ? hits[i].t : kInfinity;
        if (refT > gotT) ++c.referenceFarther;
        else ++c.candidateFarther;
        break;
      }
    }
  }
  return c;
}

HitComparison compareOcclusion(const std::vector<std::uint8_t>& reference, const std::vector<std::uint8_t>& occluded) {
  HitComparison c;
  c.rays = std::min(reference.size(), occluded.size());
  c.mismatches = std::max(reference.size(), occluded.size()) - c.rays;
  for (std::size_t i = 0; i < c.rays; ++i) {
    if ((reference[i] != 0) == (occluded[i] != 0)) {
      ++c.sameTriangle;
    } else {
      if (c.mismatches == 0) c.firstMismatch = i;
      ++c.mismatches;
      if (occluded[i] != 0) ++c.referenceFarther;
      else ++c.candidateFarther;
    }
  }
  return c;
}

namespace {

/// Sorts each mismatch by which answers exact arithmetic allows. The arbiter
/// is brute force, so the mismatches are shared out over the host's threads.
/// `allowed(i, answers)` says whether answers permit (reference, candidate) for ray i.
template <typename IsMismatch, typename Allowed>
void arbitrate(HitComparison& c, const std::vector<Vec3>& vertices, const std::vector<Ray>& rays, std::size_t count,
               std::size_t cap, IsMismatch&& isMismatch, Allowed&& allowed) {
  std::vector<std::size_t> chosen;
  for (std::size_t i = 0; i < count && chosen.size() < cap; ++i)
    if (isMismatch(i)) chosen.push_back(i);
  enum Verdict : std::uint8_t { kReferenceError, kRoundingTie, kCandidateError };
  std::vector<std::uint8_t> verdicts(chosen.size());
  const std::size_t workers =
      std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, std::max<std::size_t>(1, chosen.size()));
  std::vector<std::thread> threads;
  for (std::size_t w = 0; w < workers; ++w)
    threads.emplace_back([&, w] {
      for (std::size_t k = w; k < chosen.size(); k += workers) {
        const ExactAnswers answers(vertices, rays[chosen[k]]);
        const auto [referenceAllowed, candidateAllowed] = allowed(chosen[k], answers);
        verdicts[k] = !candidateAllowed ? kCandidateError : (referenceAllowed ? kRoundingTie : kReferenceError);
      }
    });
  for (std::thread& t : threads) t.join();
  c.arbitrated = true;
  c.referenceErrors = std::size_t(std::count(verdicts.begin(), verdicts.end(), kReferenceError));
  c.roundingTies = std::size_t(std::count(verdicts.begin(), verdicts.end(), kRoundingTie));
  c.candidateErrors = std::size_t(std::count(verdicts.begin(), verdicts.end(), kCandidateError));
  c.undecided = c.mismatches - chosen.size();
}

}  // namespace

void arbitrateClosestHits(HitComparison& c, const std::vector<Vec3>& vertices, const std::vector<Ray>& rays,
                          const std::vector<ReferenceHit>& reference, const std::vector<GpuHit>& hits,
                          std::size_t cap) {
  const std::size_t n = std::min({rays.size(), reference.size(), hits.size()});
  auto isMismatch = [&](std::size_t i) { return agreement(reference[i], hits[i]) == Agreement::Mismatch; };
  static_assert(kNoReferenceHit == ExactAnswers::kNoTriangle && GpuHit::kNoHit == ExactAnswers::kNoTriangle);
  auto allowed = [&](std::size_t i, const ExactAnswers& answers) {
    return std::pair{answers.allowsClosest(reference[i].triangle, reference[i].t),
                     answers.allowsClosest(hits[i].triangle, hits[i].t)};
  };
  arbitrate(c, vertices, rays, n, cap, isMismatch, allowed);
}

void arbitrateOcclusion(HitComparison& c, const std::vector<Vec3>& vertices, const std::vector<Ray>& rays,
                        const std::vector<std::uint8_t>& reference, const std::vector<std::uint8_t>& occluded,
                        std::size_t cap) {
  const std::size_t n = std::min({rays.size(), reference.size(), occluded.size()});
  auto isMismatch = [&](std::size_t i) { return (reference[i] != 0) != (occluded[i] != 0); };
  auto allowed = [&](std::size_t i, const ExactAnswers& answers) {
    return std::pair{answers.allowsOcclusion(reference[i] != 0), answers.allowsOcclusion(occluded[i] != 0)};
  };
  arbitrate(c, vertices, rays, n, cap, isMismatch, allowed);
}

}  // namespace penumbra::cuda
