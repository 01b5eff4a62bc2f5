// The denoiser's regression stage: first-order weighted least squares of a noisy estimate on
// the film's features in local windows, in the manner of NFOR (Bitterli et al. 2016).
#pragma once

#include <vector>

#include "raytrace/denoise_atrous.h"

namespace ph::raytrace::denoise {

// Fits, in the window of (2 r + 1)² pixels about every `o.regression_stride`-th pixel p (r =
// o.regression_radius), the demodulated noisy values y_q by y_q ≈ βᵀ x_q with x_q = [1,
// f_q − f_p] and f = (albedo, normal, depth relative to p's, coverage, screen offset / r,
// direct-light visibility):
// NFOR's eq. 5 with ridge o.regression_ridge on the feature columns, solved in double
// precision. The weights w_pq compare the luminance of `guide_signal` (an independent or much
// smoother estimate, e.g. the à-trous output) at p and q against its noise
// (o.regression_bandwidth standard deviations) and a relative tolerance. Every window then
// predicts each of its pixels, and a pixel's value is the w-weighted mean of the predictions
// of the windows that hold it (NFOR's collaborative filtering, §5.2).
// noisy.size() and guide_signal.c/var sizes are film.width × film.height; returns the
// demodulated estimate, never negative or non-finite.
std::vector<Color> RegressionFilter(const Film& film, const std::vector<Guide>& guide,
                                    const std::vector<Color>& noisy,
                                    const Demodulated& guide_signal, const DenoiseOptions& o,
                                    int threads);

}  // namespace ph::raytrace::denoise
