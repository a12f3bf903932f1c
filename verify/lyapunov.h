#pragma once
/// @file
/// The channel's tangent barrier Lyapunov function and the error bounds it implies
/// (doc 01 s5). The envelope monitor along trajectories (issue 4) builds on these.

namespace tricert::verify {

/// s = pi e1^2 / (2 kb^2), the argument of the tangent barrier; s < pi/2 for |e1| < kb.
double TangentBlfArgument(double e1, double kb);

/// The barrier term of V, (kb^2/pi) tan(s), s = TangentBlfArgument(e1, kb).
double TangentBlfBarrier(double e1, double kb);

/// V = (kb^2/pi) tan(pi e1^2 / (2 kb^2)) + e2^2/2 + dtilde^2/2 + ef^2/2, for |e1| < kb:
/// the one V of the envelope monitor (verify/envelope.h) and the decay proof
/// (verify/interval_proof.h; its interval enclosure uses the rewritten form of doc 02 s2).
double TangentBlfLyapunov(double e1, double e2, double dtilde, double ef, double kb);

/// The bound on |e1| implied by V <= B for the tangent BLF:
///   |e1| <= kb sqrt((2/pi) atan(pi B / kb^2)) < kb      (B >= 0).
double TangentBlfErrorBound(double B, double kb);

/// The paper's printed bound, that of the logarithmic BLF: kb sqrt(1 - exp(-2 B / kb^2)).
/// It does not follow from the paper's tangent BLF; kept only to show the difference.
double LogBlfErrorBound(double B, double kb);

/// The envelope B(t) = (V0 - M/rho) e^(-rho t) + M/rho, solution of B' = -rho B + M; for
/// rho = 0 its limit V0 + M t. A negative rho (gains outside the paper's conditions, with
/// c_a >= 0 the paper's chain still gives V' <= -rho V + M) gives a growing envelope.
double LyapunovEnvelope(double v0, double rho, double m, double t);

}  // namespace tricert::verify
