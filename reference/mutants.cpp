// mutants.cpp: the classic mistakes, each a small variation of the model answer.
// kfgrade runs them beside the reference on the same scenarios; a submission that
// agrees with a mutant on a scenario gets that mistake's name in its feedback.
// A variant is named by its diagnosis kind (grader/catalogue.py), with an optional
// "~detail" to tell apart two ways of making the same mistake.
#include "harness.h"

namespace {

using Keys = std::vector<Keyframe>;
const float kPi = glm::pi<float>();

// ---- shared pieces ------------------------------------------------------------------

glm::vec3 OneSidedOrCentral(const Keys& k, int i) {
    const int n = int(k.size());
    const int a = i > 0 ? i - 1 : 0, b = i < n - 1 ? i + 1 : n - 1;
    return (k[b].pos - k[a].pos) / (k[b].time - k[a].time);
}
// Time-blind (Catmull-Rom) tangent in units of s: half the neighbours' difference.
glm::vec3 CatmullRomTangent(const Keys& k, int i) {
    const int n = int(k.size());
    const int a = i > 0 ? i - 1 : 0, b = i < n - 1 ? i + 1 : n - 1;
    return (k[b].pos - k[a].pos) / float(b - a);
}
float Duration(const Keys& k, int seg) { return k[seg + 1].time - k[seg].time; }

glm::vec3 HermiteForm(const glm::vec3& p0, const glm::vec3& m0, const glm::vec3& p1, const glm::vec3& m1, float s) {
    const float s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
}
glm::vec3 BezierForm(const glm::vec3& b0, const glm::vec3& b1, const glm::vec3& b2, const glm::vec3& b3, float s) {
    const float u = 1 - s;
    return u * u * u * b0 + 3 * s * u * u * b1 + 3 * s * s * u * b2 + s * s * s * b3;
}
glm::vec3 BSplineWindow(const Keys& k, int first, float s, float scale) {
    const int n = int(k.size());
    auto c = [&](int j) { return k[glm::clamp(j, 0, n - 1)].pos; };
    const float u = 1 - s, s2 = s * s, s3 = s2 * s;
    return (u * u * u * c(first) + (3 * s3 - 6 * s2 + 4) * c(first + 1) + (-3 * s3 + 3 * s2 + 3 * s + 1) * c(first + 2) +
            s3 * c(first + 3)) *
           scale;
}
glm::quat Nlerp(const glm::quat& a, const glm::quat& b, float s) { return glm::normalize(a * (1 - s) + b * s); }
glm::quat SlerpFormula(const glm::quat& a, const glm::quat& b, float s) {
    const float c = glm::clamp(glm::dot(a, b), -1.0f, 1.0f);
    if (std::fabs(c) > 0.9995f) return Nlerp(a, b, s);
    const float th = std::acos(c);
    return (std::sin((1 - s) * th) * a + std::sin(s * th) * b) / std::sin(th);
}
Keys Transposed(const Keys& k) {
    Keys t = k;
    for (Keyframe& key : t) key.ori = glm::transpose(key.ori);
    return t;
}
glm::mat3 EulerWithYawDelta(const Keys& k, int seg, float s, float (*wrap)(float)) {
    float y0, p0, r0, y1, p1, r1;
    ConvMatToEuler(k[seg].ori, y0, p0, r0);
    ConvMatToEuler(k[seg + 1].ori, y1, p1, r1);
    return ConvEulerToMat(y0 + s * wrap(y1 - y0), p0 + s * (p1 - p0), r0 + s * (r1 - r0));
}

// ---- the template's stubs -------------------------------------------------------------

glm::vec3 StubPosition(const Keys& k, int seg, float) { return k[seg].pos; }
glm::mat3 StubOrientation(const Keys& k, int seg, float) { return k[seg].ori; }

// ---- linear ---------------------------------------------------------------------------

glm::vec3 LinearReversed(const Keys& k, int seg, float s) { return InterpolatePositionLinear(k, seg, 1 - s); }

// ---- Hermite --------------------------------------------------------------------------

glm::vec3 HermiteUnscaled(const Keys& k, int seg, float s) {
    return HermiteForm(k[seg].pos, OneSidedOrCentral(k, seg), k[seg + 1].pos, OneSidedOrCentral(k, seg + 1), s);
}
glm::vec3 HermiteTimeBlind(const Keys& k, int seg, float s) {
    return HermiteForm(k[seg].pos, CatmullRomTangent(k, seg), k[seg + 1].pos, CatmullRomTangent(k, seg + 1), s);
}
glm::vec3 HermiteSwappedBasis(const Keys& k, int seg, float s) {
    const float T = Duration(k, seg);
    // p1 and m0 trade basis functions.
    return HermiteForm(k[seg].pos, k[seg + 1].pos, OneSidedOrCentral(k, seg) * T, OneSidedOrCentral(k, seg + 1) * T, s);
}
glm::vec3 HermiteZeroEndTangents(const Keys& k, int seg, float s) {
    const int n = int(k.size());
    const float T = Duration(k, seg);
    const glm::vec3 m0 = seg == 0 ? glm::vec3(0) : OneSidedOrCentral(k, seg) * T;
    const glm::vec3 m1 = seg + 1 == n - 1 ? glm::vec3(0) : OneSidedOrCentral(k, seg + 1) * T;
    return HermiteForm(k[seg].pos, m0, k[seg + 1].pos, m1, s);
}
glm::vec3 HermiteReversed(const Keys& k, int seg, float s) { return InterpolatePositionHermite(k, seg, 1 - s); }
// The global keyframes instead of the argument: in the student's program they are the same
// keys; the harness puts other keys (of the same count) in the global while it samples.
glm::vec3 HermiteGlobalKeys(const Keys&, int seg, float s) { return InterpolatePositionHermite(keyframes, seg, s); }

// ---- Bezier ---------------------------------------------------------------------------

glm::vec3 BezierWithTangents(const Keys& k, int seg, float s, const glm::vec3& m0, const glm::vec3& m1, float third) {
    const glm::vec3 b0 = k[seg].pos, b3 = k[seg + 1].pos;
    return BezierForm(b0, b0 + m0 * third, b3 - m1 * third, b3, s);
}
glm::vec3 BezierNoThird(const Keys& k, int seg, float s) {
    const float T = Duration(k, seg);
    return BezierWithTangents(k, seg, s, OneSidedOrCentral(k, seg) * T, OneSidedOrCentral(k, seg + 1) * T, 1.0f);
}
glm::vec3 BezierWrongSign(const Keys& k, int seg, float s) {
    const float T = Duration(k, seg);
    return BezierWithTangents(k, seg, s, OneSidedOrCentral(k, seg) * T, OneSidedOrCentral(k, seg + 1) * T, -1.0f / 3);
}
glm::vec3 BezierUnscaled(const Keys& k, int seg, float s) {
    return BezierWithTangents(k, seg, s, OneSidedOrCentral(k, seg), OneSidedOrCentral(k, seg + 1), 1.0f / 3);
}
glm::vec3 BezierTimeBlind(const Keys& k, int seg, float s) {
    return BezierWithTangents(k, seg, s, CatmullRomTangent(k, seg), CatmullRomTangent(k, seg + 1), 1.0f / 3);
}
glm::vec3 BezierReversed(const Keys& k, int seg, float s) { return InterpolatePositionBezier(k, seg, 1 - s); }
glm::vec3 BezierGlobalKeys(const Keys&, int seg, float s) { return InterpolatePositionBezier(keyframes, seg, s); }

// ---- B-spline -------------------------------------------------------------------------

glm::vec3 BSplineShiftedAhead(const Keys& k, int seg, float s) { return BSplineWindow(k, seg, s, 1.0f / 6); }
glm::vec3 BSplineShiftedBehind(const Keys& k, int seg, float s) { return BSplineWindow(k, seg - 2, s, 1.0f / 6); }
glm::vec3 BSplineNoSixth(const Keys& k, int seg, float s) { return BSplineWindow(k, seg - 1, s, 1.0f); }
glm::vec3 BSplineInterpolating(const Keys& k, int seg, float s) { return InterpolatePositionHermite(k, seg, s); }
glm::vec3 BSplineCatmullRom(const Keys& k, int seg, float s) { return HermiteTimeBlind(k, seg, s); }
glm::vec3 BSplineReversed(const Keys& k, int seg, float s) { return InterpolatePositionBSpline(k, seg, 1 - s); }
// The first control point clamped, the last not: on the last segment c_{i+2} is keys[n],
// past the end; the harness's vectors hold zero keys there (harness_main.cpp), the same for
// the submission and for this mutant.
glm::vec3 BSplinePastLastKey(const Keys& k, int seg, float s) {
    const glm::vec3 c0 = k[seg > 0 ? seg - 1 : 0].pos, c1 = k[seg].pos, c2 = k[seg + 1].pos, c3 = k[seg + 2].pos;
    const float u = 1 - s, s2 = s * s, s3 = s2 * s;
    return (u * u * u * c0 + (3 * s3 - 6 * s2 + 4) * c1 + (-3 * s3 + 3 * s2 + 3 * s + 1) * c2 + s3 * c3) / 6.0f;
}

// ---- slerp ----------------------------------------------------------------------------

glm::mat3 SlerpLongPath(const Keys& k, int seg, float s) {
    return glm::mat3_cast(glm::normalize(SlerpFormula(glm::quat_cast(k[seg].ori), glm::quat_cast(k[seg + 1].ori), s)));
}
// The quaternion conjugate q* = (w, -x, -y, -z) where the lecture's 共役解 is -q; then the
// slerp formula as written, or a slerp that takes the short way itself (glm::slerp).
glm::mat3 SlerpConjugateNotNegated(const Keys& k, int seg, float s, bool short_way) {
    const glm::quat a = glm::quat_cast(k[seg].ori);
    glm::quat b = glm::quat_cast(k[seg + 1].ori);
    if (glm::dot(a, b) < 0) b = glm::conjugate(b);
    if (short_way && glm::dot(a, b) < 0) b = -b;
    return glm::mat3_cast(glm::normalize(SlerpFormula(a, b, s)));
}
glm::mat3 SlerpConjugateFormula(const Keys& k, int seg, float s) { return SlerpConjugateNotNegated(k, seg, s, false); }
glm::mat3 SlerpConjugateShortWay(const Keys& k, int seg, float s) { return SlerpConjugateNotNegated(k, seg, s, true); }
glm::mat3 SlerpNlerp(const Keys& k, int seg, float s) {
    const glm::quat a = glm::quat_cast(k[seg].ori);
    glm::quat b = glm::quat_cast(k[seg + 1].ori);
    if (glm::dot(a, b) < 0) b = -b;
    return glm::mat3_cast(Nlerp(a, b, s));
}
// Gives up on small turns: the first key while the quaternions' dot product is above 0.99
// (turns under about 16 degrees), so the orientation holds still, then snaps.
glm::mat3 SlerpHoldsStill(const Keys& k, int seg, float s) {
    const glm::quat a = glm::quat_cast(k[seg].ori), b = glm::quat_cast(k[seg + 1].ori);
    return std::fabs(glm::dot(a, b)) > 0.99f ? k[seg].ori : InterpolateOrientationSlerp(k, seg, s);
}
glm::mat3 SlerpTransposed(const Keys& k, int seg, float s) { return InterpolateOrientationSlerp(Transposed(k), seg, s); }
glm::mat3 SlerpReversed(const Keys& k, int seg, float s) { return InterpolateOrientationSlerp(k, seg, 1 - s); }
glm::mat3 MatrixLerp(const Keys& k, int seg, float s) { return k[seg].ori * (1 - s) + k[seg + 1].ori * s; }

// ---- Euler ----------------------------------------------------------------------------

float NoWrap(float d) { return d; }
float WrapDownOnly(float d) { return d > kPi ? d - 2 * kPi : d; }
float WrapUpOnly(float d) { return d <= -kPi ? d + 2 * kPi : d; }
glm::mat3 EulerNoWrap(const Keys& k, int seg, float s) { return EulerWithYawDelta(k, seg, s, NoWrap); }
glm::mat3 EulerWrapDownOnly(const Keys& k, int seg, float s) { return EulerWithYawDelta(k, seg, s, WrapDownOnly); }
glm::mat3 EulerWrapUpOnly(const Keys& k, int seg, float s) { return EulerWithYawDelta(k, seg, s, WrapUpOnly); }
// Wraps both ways, the second with the sign of the first: -310 degrees becomes -670.
float WrapSignTypo(float d) { return d > kPi ? d - 2 * kPi : d < -kPi ? d - 2 * kPi : d; }
glm::mat3 EulerWrapSignTypo(const Keys& k, int seg, float s) { return EulerWithYawDelta(k, seg, s, WrapSignTypo); }
glm::mat3 EulerTransposed(const Keys& k, int seg, float s) { return InterpolateOrientationEuler(Transposed(k), seg, s); }
glm::mat3 EulerReversed(const Keys& k, int seg, float s) { return InterpolateOrientationEuler(k, seg, 1 - s); }

// Registration order is the order of preference when two mutants explain the same scenario.
const RegisterVariant kVariants[] = {
    {"linear", "not_implemented", StubPosition},
    {"linear", "reversed_s", LinearReversed},
    {"hermite", "not_implemented", StubPosition},
    {"hermite", "unscaled_tangents", HermiteUnscaled},
    {"hermite", "time_blind_tangents", HermiteTimeBlind},
    {"hermite", "swapped_basis", HermiteSwappedBasis},
    {"hermite", "zero_end_tangents", HermiteZeroEndTangents},
    {"hermite", "reversed_s", HermiteReversed},
    {"hermite", "reads_global_keyframes", HermiteGlobalKeys},
    {"bezier", "not_implemented", StubPosition},
    {"bezier", "no_third", BezierNoThird},
    {"bezier", "wrong_sign", BezierWrongSign},
    {"bezier", "unscaled_tangents", BezierUnscaled},
    {"bezier", "time_blind_tangents", BezierTimeBlind},
    {"bezier", "reversed_s", BezierReversed},
    {"bezier", "reads_global_keyframes", BezierGlobalKeys},
    {"bspline", "not_implemented", StubPosition},
    {"bspline", "window_shifted~ahead", BSplineShiftedAhead},
    {"bspline", "window_shifted~behind", BSplineShiftedBehind},
    {"bspline", "missing_sixth", BSplineNoSixth},
    {"bspline", "interpolating~hermite", BSplineInterpolating},
    {"bspline", "interpolating~catmull_rom", BSplineCatmullRom},
    {"bspline", "reversed_s", BSplineReversed},
    {"bspline", "past_last_key", BSplinePastLastKey},
    {"slerp", "not_implemented", StubOrientation},
    {"slerp", "long_path", SlerpLongPath},
    {"slerp", "conjugate_instead_of_negated~short_way", SlerpConjugateShortWay},
    {"slerp", "conjugate_instead_of_negated~formula", SlerpConjugateFormula},
    {"slerp", "nlerp", SlerpNlerp},
    {"slerp", "holds_still", SlerpHoldsStill},
    {"slerp", "transposed", SlerpTransposed},
    {"slerp", "matrix_lerp", MatrixLerp},
    {"slerp", "reversed_s", SlerpReversed},
    {"euler", "not_implemented", StubOrientation},
    {"euler", "yaw_wrap~one_way_down", EulerWrapDownOnly},
    {"euler", "yaw_wrap~one_way_up", EulerWrapUpOnly},
    {"euler", "yaw_wrap~none", EulerNoWrap},
    {"euler", "yaw_wrap~sign_typo", EulerWrapSignTypo},
    {"euler", "transposed", EulerTransposed},
    {"euler", "matrix_lerp", MatrixLerp},
    {"euler", "reversed_s", EulerReversed},
};

}  // namespace
