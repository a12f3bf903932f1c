#pragma once
/// @file
/// The interval type of the decay proof (doc 02 s2): common/interval.h's rigorous
/// MPFR-rounded Boost.Interval, the one interval type of the project (it also serves the
/// controller scalar list). Compile users with -frounding-math.

#include "common/interval.h"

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

}  // namespace tricert::verify
