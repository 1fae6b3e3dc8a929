/* Multi-sensor place recognition (placerec). */
#pragma once

#include <placerec/verify/GeometricVerifier.h>

namespace placerec
{
/** The gates every verification of a loop passes, whichever geometry fitted
 * its transform: enough inliers, no rival, the inlier ratio, a plausible
 * translation, roll and pitch, and (`uncertain`: points with covariances)
 * a determined transform. Sets `accepted` and `reason`. */
void applyVerificationGates(VerificationResult& res, const VerificationOptions& options, bool uncertain);

}  // namespace placerec
