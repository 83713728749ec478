#pragma once
// Why a render holds fewer samples than asked for; both renderers
// (raytrace's render(), cuda's renderOnGpu) say it the same way.
namespace penumbra {

enum class Completion { Complete, TimeLimit, Cancelled };

}  // namespace penumbra
