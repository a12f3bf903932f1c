#pragma once
/// @file
/// The interval types of the decay proof (doc 02 s2): common/upward_interval.h's
/// UpwardInterval, rounded upward once per proof with double-precision cos/sin, for the
/// branch and bound, and common/interval.h's MPFR-rounded Interval (the one interval type of
/// the controller scalar list) for the public enclosure results and as the cross-check.
/// Compile users with -frounding-math.

#include "common/interval.h"
#include "common/upward_interval.h"

namespace tricert::verify {

using ::tricert::Interval;
using ::tricert::IntervalPolicies;
using ::tricert::MpfrAtan;
using ::tricert::MpfrCos;
using ::tricert::MpfrSin;
using ::tricert::MpfrTan;
using ::tricert::MpfrTranscRounding;
using ::tricert::Opaque;
using ::tricert::RoundDir;
using ::tricert::RoundingIsUpward;
using ::tricert::UpwardInterval;
using ::tricert::UpwardRoundingScope;

}  // namespace tricert::verify
