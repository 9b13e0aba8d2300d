"""Every sentence a student reads, in English and Japanese, from one place.

A diagnosis carries a code and facts (where, expected, got); reporters turn it
into words here. Entries are keyed by the full code ("bezier.no_third") or, for
the kinds every part shares, by the kind alone ("non_finite").
"""

from __future__ import annotations

import re
from dataclasses import dataclass

LANGS = ("en", "ja")


@dataclass(frozen=True)
class Entry:
    """What happened, and what to try."""

    what_en: str
    what_ja: str
    hint_en: str = ""
    hint_ja: str = ""


E = Entry
CATALOGUE: dict[str, Entry] = {
    # ---- kinds that every part shares
    "not_implemented": E("This function still behaves like the template's stub.",
                         "この関数はテンプレートのまま（未実装）のようです。",
                         "Replace the TODO stub with the interpolation of the lecture.",
                         "TODO の部分を講義の補間式で実装してください。"),
    "non_finite": E("The function returned NaN or infinity.", "関数が NaN または無限大を返しました。",
                    "Look for a division by zero or acos/asin/sqrt of a value out of range (clamp it).",
                    "ゼロ除算や、範囲外の値に対する acos・asin・sqrt がないか確認してください（値をクランプする）。"),
    "crashed": E("This part's run crashed: {detail}.", "この部分の実行がクラッシュしました（{detail}）。",
                 "Check array indices (seg - 1, seg + 2 at the ends), divisions, and what runs at start-up; "
                 "running the program yourself shows where it stops.",
                 "配列の添字（両端の seg - 1, seg + 2 など）、除算、起動時に実行される処理を確認してください。"
                 "手元でプログラムを実行すると、どこで止まるか分かります。"),
    "timeout": E("This part's run did not finish in time ({detail}).", "この部分の実行が時間内に終わりませんでした（{detail}）。",
                 "Look for a loop that never ends.", "終わらないループがないか確認してください。"),
    "wrong": E("Wrong values.", "値が正しくありません。",
               "Compare your formula with the lecture slides term by term.",
               "講義資料の式と一項ずつ見比べてください。"),
    "not_rotation": E("The matrix returned is not a rotation (||M^T M - I|| = {orthonormality:.3g}).",
                      "返された行列が回転行列ではありません（||M^T M - I|| = {orthonormality:.3g}）。",
                      "Interpolate quaternions or angles, then convert; normalise the quaternion before converting.",
                      "行列の要素を直接補間せず、四元数や角度を補間してから変換し、四元数は正規化してください。"),
    "reversed_s": E("The interpolation runs backwards: s = 0 gives the next key and s = 1 this one.",
                    "補間の向きが逆です（s = 0 で次のキー、s = 1 で現在のキーになっています）。",
                    "At s = 0 the result must be keys[seg], at s = 1 keys[seg + 1].",
                    "s = 0 で keys[seg]、s = 1 で keys[seg + 1] になるようにしてください。"),
    "transposed": E("The rotation is transposed (the inverse rotation): row and column are swapped.",
                    "回転行列が転置されています（逆回転）。行と列が入れ替わっています。",
                    "GLM is column-major: m[col][row]. R02 (row 0, column 2) is m[2][0].",
                    "GLM は列優先です：m[列][行]。R02（0行2列）は m[2][0] です。"),
    "matrix_lerp": E("The matrices are blended element by element, which is no rotation in between.",
                     "行列を要素ごとに線形補間しています。途中の行列は回転行列になりません。",
                     "Convert to quaternions (or angles), interpolate those, and convert back.",
                     "四元数（または角度）に変換して補間し、行列に戻してください。"),
    "reads_global_keyframes": E(
        "The function reads the global keyframes instead of its argument keys. In your own program the two hold "
        "the same keys, so there it looks right; the grader calls the function with other keys, and it answered "
        "for the keys in keyframes.{with_keys}",
        "関数が引数の keys ではなく、グローバル変数の keyframes を読んでいます。自分のプログラムでは両者が同じキーなので"
        "正しく見えますが、採点では別のキーを渡して関数を呼ぶため、keyframes のキーについての値が返ってきました。{with_keys}",
        "Inside the function use only keys (and keys.size()); a helper function it calls (a tangent, a velocity) "
        "gets keys as an argument too.",
        "関数の中では keys（と keys.size()）だけを使ってください。そこから呼ぶ補助関数（接線や速度の計算など）にも "
        "keys を引数で渡します。"),
    # ---- Hermite and Bezier
    "unscaled_tangents": E("The tangents are not scaled by the segment's duration T.",
                           "接線が区間の長さ T でスケールされていません。",
                           "With s in [0, 1], the tangents are m0 = v_i T and m1 = v_{i+1} T (v is a velocity per second).",
                           "s は [0, 1] なので、接線は m0 = v_i T, m1 = v_{i+1} T です（v は秒あたりの速度）。"),
    "time_blind_tangents": E("The tangents ignore the key times (Catmull-Rom (p_{i+1} - p_{i-1}) / 2); they are right only when keys are evenly spaced in time.",
                             "接線がキーの時刻を使っていません（Catmull-Rom の (p_{i+1} - p_{i-1}) / 2）。時刻が等間隔のときしか正しくありません。",
                             "v_i = (p_{i+1} - p_{i-1}) / (t_{i+1} - t_{i-1}), then m = v T.",
                             "v_i = (p_{i+1} - p_{i-1}) / (t_{i+1} - t_{i-1}) とし、m = v T としてください。"),
    "hermite.swapped_basis": E("Two basis functions are swapped: (s^3 - 2s^2 + s) belongs to m0 and (-2s^3 + 3s^2) to p1.",
                               "基底関数が入れ替わっています。(s^3 - 2s^2 + s) は m0 に、(-2s^3 + 3s^2) は p1 に掛けます。",
                               "P(s) = (2s^3-3s^2+1) p0 + (s^3-2s^2+s) m0 + (-2s^3+3s^2) p1 + (s^3-s^2) m1.",
                               "P(s) = (2s^3-3s^2+1) p0 + (s^3-2s^2+s) m0 + (-2s^3+3s^2) p1 + (s^3-s^2) m1 です。"),
    "hermite.zero_end_tangents": E("The tangents at the first and last keys are zero.",
                                   "最初と最後のキーでの接線がゼロになっています。",
                                   "At the ends use one-sided velocities: v_0 = (p_1 - p_0) / (t_1 - t_0), and likewise at the last key.",
                                   "両端では片側差分を使います：v_0 = (p_1 - p_0) / (t_1 - t_0)、最後のキーも同様です。"),
    "bezier.no_third": E("The inner control points lack the 1/3: b1 = p0 + m0 instead of p0 + m0/3.",
                         "内側の制御点に 1/3 がありません（b1 = p0 + m0/3 のところが p0 + m0）。",
                         "b1 = p_i + m0 / 3 and b2 = p_{i+1} - m1 / 3: then the Bezier curve is the Hermite curve.",
                         "b1 = p_i + m0/3, b2 = p_{i+1} - m1/3 とすると、ベジェ曲線はエルミート曲線と一致します。"),
    "bezier.wrong_sign": E("The inner control points have the wrong sign: b1 = p0 - m0/3 or b2 = p1 + m1/3.",
                           "内側の制御点の符号が逆です（b1 = p0 - m0/3 や b2 = p1 + m1/3）。",
                           "b1 goes forward along m0 (p_i + m0/3), b2 back along m1 (p_{i+1} - m1/3).",
                           "b1 は m0 の向きへ（p_i + m0/3）、b2 は m1 の逆向きへ（p_{i+1} - m1/3）置きます。"),
    # ---- B-spline
    "bspline.window_shifted": E("The B-spline uses the wrong four control points (the window is shifted).",
                                "Bスプラインで使う4つの制御点がずれています。",
                                "Segment i uses c_{i-1}, c_i, c_{i+1}, c_{i+2}, with indices clamped to [0, n-1].",
                                "区間 i では c_{i-1}, c_i, c_{i+1}, c_{i+2} を使い、添字は [0, n-1] にクランプします。"),
    "bspline.missing_sixth": E("The B-spline basis is missing the factor 1/6.", "Bスプラインの基底関数に 1/6 がありません。",
                               "The four basis functions sum to 6 before the division by 6; afterwards they sum to 1.",
                               "4つの基底関数の和は 6 なので、6 で割って和を 1 にします。"),
    "bspline.interpolating": E("This is an interpolating spline (through the keys), not the uniform B-spline.",
                               "キーを通る補間スプラインになっています。一様Bスプラインではありません。",
                               "The uniform cubic B-spline approximates: it does not pass through the keys. Use the B-spline basis.",
                               "一様3次Bスプラインはキーを通りません。Bスプラインの基底関数を使ってください。"),
    "bspline.past_last_key": E(
        "On the last segment the B-spline reads past the last key: c_{i+2} is keys[n], which does not exist "
        "(in your program it is whatever memory lies after the keys, so the end of the curve may even look fine).",
        "最後の区間で、Bスプラインが最後のキーの先を読んでいます。c_{i+2} が存在しない keys[n] になっています"
        "（自分のプログラムではキーの後ろにあるメモリの値になるため、曲線の終わりがたまたま正しく見えることもあります）。",
        "Clamp every control point index to [0, n-1]: c_j = keys[clamp(j, 0, n - 1)].pos, at both ends.",
        "制御点の添字はすべて [0, n-1] にクランプしてください：c_j = keys[clamp(j, 0, n - 1)].pos（両端とも）。"),
    # ---- slerp
    "slerp.long_path": E("The interpolation turns the long way round: the keys' quaternions have a negative dot product and one was not negated.",
                         "遠回りに回転しています。キーの四元数の内積が負なのに、共役解（−q：同じ姿勢を表すもう一つの四元数）に取り替えていません。",
                         "q and -q are the same orientation: if dot(q0, q1) < 0, use -q1 so that slerp takes the short way.",
                         "q と -q は同じ姿勢です。dot(q0, q1) < 0 なら q1 を -q1 にしてから補間してください。"),
    "slerp.conjugate_instead_of_negated": E(
        "Where the keys' quaternions have a negative dot product, the code takes the quaternion conjugate "
        "q* = (w, -x, -y, -z) instead of -q: q* is another rotation (its axis flipped), so the turn goes wrong.",
        "キーの四元数の内積が負のとき、−q ではなく共役四元数 q* = (w, −x, −y, −z) を使っています。"
        "q* は軸が反転した別の回転です。講義の「共役解」は −q（4 成分すべての符号を反転した、同じ姿勢を表す四元数）のことです。",
        "Negate all four components (use -q, the same orientation), not only x, y and z.",
        "x, y, z だけでなく、4 成分すべての符号を反転してください（−q は同じ姿勢です）。"),
    "slerp.nlerp": E("This is normalized linear interpolation (nlerp), not slerp: the speed is not constant, and on big turns it is off by degrees.",
                     "正規化線形補間（nlerp）になっています。角速度が一定でなく、大きな回転では数度ずれます。",
                     "Use sin((1-s)θ)/sin θ and sin(sθ)/sin θ as the weights (θ = acos(dot)); keep nlerp only for nearly equal quaternions.",
                     "重みに sin((1-s)θ)/sin θ と sin(sθ)/sin θ（θ = acos(内積)）を使ってください。nlerp はほぼ等しい四元数のときだけにします。"),
    # ---- Euler
    "slerp.holds_still": E(
        "On small turns (here up to {largest_held:.1f}°) the orientation holds still at one key, then snaps to the "
        "next: on a {turn:.1f}° turn it is {errors} off at s = {s_values}.",
        "小さな回転（ここでは {largest_held:.1f}° まで）で、姿勢が一方のキーのまま止まり、次のキーで跳んでいます："
        "{turn:.1f}° の回転で、s = {s_values} のとき {errors} ずれています。",
        "A slerp that returns one of the keys when the quaternions are nearly equal (their dot product close to 1) "
        "does this. There, interpolate linearly and normalise (nlerp) instead: for small angles that is exact enough.",
        "四元数がほぼ等しいとき（内積が 1 に近いとき）に一方のキーをそのまま返す slerp がこうなります。その場合は"
        "線形補間してから正規化（nlerp）してください。小さな角度ならそれで十分正確です。"),
    "euler.yaw_wrap": E("Yaw is not interpolated the short way across ±180 degrees{direction}.{turns}",
                        "ヨー角が ±180° をまたぐとき近い方を回っていません{direction}。{turns}",
                        "Bring the yaw difference into (-π, π]: subtract 2π if it is above π, add 2π if it is -π or below.",
                        "ヨー角の差を (-π, π] に収めてください：π より大きければ 2π を引き、-π 以下なら 2π を足します。"),
    # ---- playback
    "playback.not_clamped": E("The time step is not clamped: after a stall of {raw:.3f} s the animation jumped {jump:.3f} s.",
                              "時間の刻みがクランプされていません：{raw:.3f} 秒止まった後、アニメーションが {jump:.3f} 秒進みました。",
                              "Limit the elapsed time of one idle call to 0.1 s: if (dt > 0.1) dt = 0.1;",
                              "1回の idle で進める時間を 0.1 秒までにしてください：if (dt > 0.1) dt = 0.1;"),
    "playback.per_frame": E("The animation advances by a fixed amount per frame, not by the clock's elapsed time.",
                            "アニメーションが経過時間ではなく、1フレームごとに一定量進んでいます。",
                            "Read the clock in the idle callback and advance by the time since the last call: then the speed is the same at any frame rate.",
                            "idle で時計を読み、前回からの経過時間だけ進めてください。フレームレートに依らず同じ速さになります。"),
    "playback.whole_seconds": E(
        "The animation moves in jumps, once a second: the clock the program reads counts whole seconds (as time() "
        "does), so every frame in between sees no time pass.",
        "アニメーションが 1 秒ごとにしか進みません。読んでいる時計が秒単位（time() など）なので、その間のフレームでは"
        "時間が進まないように見えます。",
        "Read a clock with milliseconds or finer: glutGet(GLUT_ELAPSED_TIME) / 1000.0, or std::chrono::steady_clock.",
        "ミリ秒以下まで分かる時計を使ってください：glutGet(GLUT_ELAPSED_TIME) / 1000.0 や std::chrono::steady_clock。"),
    "playback.frozen": E(
        "The animation does not move: while the clock runs, the animation time stays at {time:.3f} s.",
        "アニメーションが動きません：時計が進んでも、アニメーションの時刻が {time:.3f} 秒のままです。",
        "Usual causes: the elapsed time computed in integers (a whole number of milliseconds divided by 1000 is 0 "
        "for any step under a second: divide by 1000.0), the step never added to animation_time, or the last "
        "clock reading updated before the difference is taken.",
        "よくある原因：経過時間を整数で計算している（整数のミリ秒を 1000 で割ると、1 秒未満は 0 になります。"
        "1000.0 で割ってください）、刻みを animation_time に足していない、差を取る前に前回の時刻を更新している。"),
    "playback.wrong_clamp": E(
        "The time step is clamped to {clamp:g} s, not 0.1 s: one idle call advances the animation by at most "
        "{clamp:g} s.",
        "時間の刻みが 0.1 秒ではなく {clamp:g} 秒で頭打ちになっています：1 回の idle で最大 {clamp:g} 秒"
        "しか進みません。",
        "The clamp is 0.1 seconds: with dt in seconds, if (dt > 0.1) dt = 0.1; A clamp of 0.0001 s or of 100 s "
        "comes from mixing milliseconds and seconds: turn the clock's reading into seconds first.",
        "クランプは 0.1 秒です：dt を秒で表して if (dt > 0.1) dt = 0.1; とします。0.0001 秒や 100 秒で頭打ちに"
        "なるのは、ミリ秒と秒を混同しているためです。時計の値を先に秒に直してください。"),
    "playback.no_loop": E("Playback does not start over after the last key.", "最後のキーの後、再生が最初に戻りません。",
                          "When animation_time reaches the last key's time, wrap it: animation_time = fmod(animation_time, end_time).",
                          "animation_time が最後のキーの時刻に達したら fmod(animation_time, end_time) で戻してください。"),
    "playback.not_drawn": E("The model was not drawn in {count} frame(s).", "{count} フレームでモデルが描画されませんでした。",
                            "Call DrawModel() in the display callback every frame.", "ディスプレイ関数で毎フレーム DrawModel() を呼んでください。"),
    "playback.transposed": E("The model is drawn with the transposed rotation (glMultMatrixf got a row-major matrix).",
                             "モデルが転置された回転で描画されています（glMultMatrixf に行優先の行列を渡しています）。",
                             "OpenGL and GLM are both column-major: pass glm::value_ptr of the mat4 as it is.",
                             "OpenGL も GLM も列優先です。mat4 の glm::value_ptr をそのまま渡してください。"),
    # the playback that stops: the program a student runs freezes or dies ({function}: words.stopped_function)
    "playback.timeout": E("Run as a program, it freezes: {function} does not return ({detail}), so the animation "
                          "never moves.",
                          "プログラムとして実行すると止まります：{function}から処理が戻らず（{detail}）、アニメーションが"
                          "動きません。",
                          "Look in {function}, and in what it calls, for a loop that never ends: a loop whose variable "
                          "never changes, or a condition that is never false. A GLUT callback must return at once; GLUT "
                          "calls it again for the next frame.",
                          "{function}とそこから呼ぶ処理の中に、終わらないループがないか確認してください（変数が変わらない"
                          "ループや、偽にならない条件など）。GLUT のコールバックはすぐに戻る必要があります。次のフレームでは"
                          " GLUT がもう一度呼びます。"),
    "playback.clock_wait": E("{function} waits in a loop for the clock to move within one call. The grader's clock "
                             "moves only between frames, so here that loop never ends (on your PC it waits a few "
                             "milliseconds each frame), and playback could not be checked ({detail}).",
                             "{function}が、1 回の呼び出しの中で時計が進むのをループで待っています。採点の時計はフレームの"
                             "間にしか進まないため、ここではそのループが終わらず（手元の PC では毎フレーム数ミリ秒待つだけ"
                             "です）、再生を確かめられませんでした（{detail}）。",
                             "Do not wait inside a callback: read the clock once, advance by the clamped elapsed time "
                             "and return; GLUT calls Idle again at once, as often as it can.",
                             "コールバックの中で待たないでください。時計を 1 回読み、クランプした経過時間だけ進めてすぐに"
                             "戻ります。GLUT がすぐにまた Idle を呼びます。"),
    "playback.too_slow": E("Playback did not finish in time ({detail}): {frames_done} frames went by, and the run was "
                           "still in {function}. Here a frame may take a few milliseconds at most.",
                           "再生が時間内に終わりませんでした（{detail}）。{frames_done} フレームまで進んだところで、まだ"
                           "{function}の中でした。ここでは 1 フレームに数ミリ秒しか使えません。",
                           "Look for work done every frame that need not be: a path of thousands of points, a loop "
                           "over all the keys inside another, a sleep.",
                           "毎フレーム繰り返す必要のない重い処理（数千点の軌跡の描画、キーのループの中のループ、sleep "
                           "など）がないか確認してください。"),
    "playback.crashed": E("Run as a program, it stops in {function}: {detail}.",
                          "プログラムとして実行すると、{function}で異常終了します（{detail}）。",
                          "Run your program yourself: it stops the same way. Check the indices and divisions in "
                          "{function} and in what it calls.",
                          "手元でプログラムを実行すると同じように止まります。{function}とそこから呼ぶ処理の添字や除算を"
                          "確認してください。"),
    "playback.wrong": E("The drawn pose is not the pose of the animation time the clock gives.",
                        "描画された姿勢が、時計から求まるアニメーション時刻の姿勢と一致しません。",
                        "Advance animation_time by the clamped elapsed time, find the segment containing it, and s = (t - t_i) / T.",
                        "経過時間（クランプ済み）で animation_time を進め、それを含む区間と s = (t - t_i) / T を求めてください。"),
}

# A short title of each diagnosis, shown as its heading (the code is a small identifier
# beside it): keyed like CATALOGUE, by the full code or by the kind every part shares.
TITLES: dict[str, tuple[str, str]] = {
    "not_implemented": ("Not implemented yet", "未実装"),
    "non_finite": ("NaN or infinity", "NaN・無限大"),
    "crashed": ("The run crashed", "実行がクラッシュ"),
    "timeout": ("Did not finish in time", "時間内に終わらない"),
    "wrong": ("Wrong values", "値の誤り"),
    "not_rotation": ("Not a rotation matrix", "回転行列になっていない"),
    "reversed_s": ("Runs backwards (s reversed)", "補間の向きが逆（s が逆）"),
    "transposed": ("Transposed rotation", "回転行列が転置"),
    "matrix_lerp": ("Matrices blended element by element", "行列を要素ごとに補間"),
    "reads_global_keyframes": ("Reads the global keyframes, not keys", "引数 keys でなくグローバルの keyframes を参照"),
    "unscaled_tangents": ("Tangents not multiplied by T", "接線に T を掛けていない"),
    "time_blind_tangents": ("Tangents ignore the key times", "接線がキーの時刻を使っていない"),
    "hermite.swapped_basis": ("Basis functions swapped", "基底関数の入れ替わり"),
    "hermite.zero_end_tangents": ("Zero tangents at the ends", "両端の接線がゼロ"),
    "bezier.no_third": ("Control points lack the 1/3", "制御点に 1/3 がない"),
    "bezier.wrong_sign": ("Control points on the wrong side", "制御点の符号が逆"),
    "bspline.window_shifted": ("Wrong four control points", "使う4つの制御点のずれ"),
    "bspline.missing_sixth": ("Basis missing the 1/6", "基底関数に 1/6 がない"),
    "bspline.interpolating": ("Passes through the keys (not a B-spline)", "キーを通る曲線（Bスプラインではない）"),
    "bspline.past_last_key": ("Reads past the last key", "最後のキーの先を参照"),
    "slerp.long_path": ("Turns the long way round", "遠回りの回転"),
    "slerp.conjugate_instead_of_negated": ("Conjugate q* instead of −q", "−q ではなく共役四元数 q* を使用"),
    "slerp.nlerp": ("nlerp instead of slerp", "slerp ではなく nlerp"),
    "slerp.holds_still": ("Holds still on small turns, then snaps", "小さな回転で止まり、次のキーで跳ぶ"),
    "euler.yaw_wrap": ("Yaw goes the long way across ±180°", "ヨー角が ±180° で遠回り"),
    "playback.not_clamped": ("Time step not clamped to 0.1 s", "時間の刻みを 0.1 秒にクランプしていない"),
    "playback.per_frame": ("Fixed step per frame, not the clock", "時計でなくフレームごとに一定量"),
    "playback.whole_seconds": ("Clock counts whole seconds", "秒単位の時計"),
    "playback.frozen": ("The animation does not move", "アニメーションが動かない"),
    "playback.wrong_clamp": ("Step clamped to the wrong value", "刻みのクランプ値の誤り"),
    "playback.no_loop": ("Does not loop", "ループしない"),
    "playback.not_drawn": ("Model not drawn", "モデルが描画されない"),
    "playback.transposed": ("Drawn with the transposed rotation", "転置した回転で描画"),
    "playback.wrong": ("Wrong pose for the clock's time", "時刻に対する姿勢の誤り"),
    "playback.timeout": ("The program freezes when run", "実行すると止まる"),
    "playback.crashed": ("The program stops when run", "実行すると途中で終了する"),
    "playback.clock_wait": ("Waits for the clock inside a callback", "コールバックの中で時計を待っている"),
    "playback.too_slow": ("Too slow to play", "再生が遅すぎる"),
}

# How a grading ended, in words (result.Status values, and the service's queued/running).
STATUS_TITLES: dict[str, tuple[str, str]] = {
    "graded": ("graded", "採点済み"),
    "compile_error": ("compile error", "コンパイルエラー"),
    "rejected": ("not graded", "採点できません"),
    "internal_error": ("grader error", "採点システムのエラー"),
    "queued": ("waiting", "順番待ち"),
    "running": ("grading", "採点中"),
}

PHRASES: dict[str, tuple[str, str]] = {
    # the punctuation between a label and what it labels, and between items of a list
    "colon": (": ", "："),
    "list_separator": ("; ", "；"),
    # the first line of every surface when the program a student runs freezes or dies ({function}:
    # words.stopped_function), whatever its points
    "program_freezes": ("Your program freezes when run: {function} does not return.",
                        "このプログラムは実行すると止まります：{function}から処理が戻りません。"),
    "program_freezes_main": ("Your program freezes when run: main does not reach glutMainLoop.",
                             "このプログラムは実行すると止まります：main が glutMainLoop まで進みません。"),
    "program_waits_for_clock": ("Your program's {function} waits for the clock inside one call: it could not be "
                                "played here.",
                                "{function}が 1 回の呼び出しの中で時計を待っているため、ここでは再生できませんでした。"),
    "score_capped": ("So the score is capped at {cap:g} of {max_score:g}: in this course a program that freezes or "
                     "crashes when run cannot get more (the parts add up to {uncapped:g}).",
                     "そのため、得点は {max_score:g} 点中 {cap:g} 点までになります：この課題では、実行すると止まる・"
                     "異常終了するプログラムはそれ以上の点になりません（各部分の合計は {uncapped:g} 点）。"),
    "program_crashes": ("Your program crashes when run, in {function}.",
                        "このプログラムは実行すると {function}で異常終了します。"),
    "program_ends": ("Your program ends when run, in {function}.",
                     "このプログラムは実行すると {function}で終了してしまいます。"),
    "function_main": ("main", "main "),
    "function_named": ("{function} (the function given to {registration})", "{function}（{registration} に登録した関数）"),
    "function_unnamed": ("the function given to {registration}", "{registration} に登録した関数"),
    "function_unknown": ("one of its functions", "いずれかの関数"),
    "where": ("In scenario '{scenario}', segment {seg}, s = {s:g}: expected {expected}, got {got}.",
              "シナリオ「{scenario}」の区間 {seg}、s = {s:g} で、期待値は {expected}、実際は {got} でした。"),
    "where_frame": ("In playback scenario '{scenario}', frame {frame} (clock {clock_ms} ms): expected {expected}, got {got}.",
                    "再生シナリオ「{scenario}」のフレーム {frame}（時計 {clock_ms} ms）で、期待値は {expected}、実際は {got} でした。"),
    "model_error": ("The model's vertices land up to {model_error:.3g} model units from where the reference puts them.",
                    "モデルの頂点が、参照解の位置から最大 {model_error:.3g}（モデルの単位）ずれています。"),
    "scenarios": ("Scenarios affected: {scenarios}.", "該当するシナリオ：{scenarios}。"),
    "hint": ("Hint: {hint}", "ヒント：{hint}"),
    "still_the_template": ("Still the template's stub (not implemented yet): {parts}.",
                           "{count}つの課題がまだテンプレートのままです（未実装）：{parts}。"),
    "diagnosis_heading": ("{part}: {title}", "{part}：{title}"),
    "vpl_diagnosis": ("{title} [{code}]: {message}", "{title} [{code}]：{message}"),
    "feedback_comment": ("kfgrade {score:g}/{max_score:g} ({parts}){status}.{found} The whole report is in {report}.",
                         "kfgrade {score:g}/{max_score:g} 点（{parts}）{status}。{found}詳しくは {report} を見てください。"),
    "feedback_status": ("; {status}", "：{status}"),
    "feedback_compile": ("kfgrade {score:g}/{max_score:g}: the file did not compile{where}, so none of it could be run "
                         "or graded. The compiler's message, and what it usually means, are in {report}.",
                         "kfgrade {score:g}/{max_score:g} 点：ファイルがコンパイルできなかった{where}ため、実行も採点も"
                         "できませんでした。コンパイラのメッセージとよくある原因は {report} にあります。"),
    "feedback_compile_line": (" (line {line})", "（{line} 行目）"),
    "feedback_found": (" {title}.", "{title}。"),
    "direction_up": (" (going up across +180°: that direction is not wrapped right)",
                     "（+180° を越えて増える向き：この向きの処理が正しくありません）"),
    "direction_down": (" (going down across -180°: that direction is not wrapped right)",
                       "（-180° を越えて減る向き：この向きの処理が正しくありません）"),
    "yaw_turns": (" In scenario '{yaw_scenario}', from yaw {yaw_from:.1f}° to {yaw_to:.1f}° it turns "
                  "{yaw_turned:+.1f}°; the short way is {yaw_short:+.1f}°.",
                  "シナリオ「{yaw_scenario}」では、ヨー角 {yaw_from:.1f}° から {yaw_to:.1f}° へ {yaw_turned:+.1f}° "
                  "回っています（近い方は {yaw_short:+.1f}°）。"),
    "direction_both": ("", ""),
    "with_keys_right": (" With the grader's keys in keyframes as well, it gives the right values: using keys is the whole fix.",
                        "採点のキーを keyframes にも入れると正しい値になります。keys を使うように直せば正解です。"),
    "with_keys_also_wrong": (" Even with the grader's keys in keyframes it is not right: there is another mistake as well.",
                             "採点のキーを keyframes に入れても正しくならないので、ほかにも誤りがあります。"),
    "rotation": ("(yaw {yaw:.1f}°, pitch {pitch:.1f}°, roll {roll:.1f}°)",
                 "ヨー {yaw:.1f}°・ピッチ {pitch:.1f}°・ロール {roll:.1f}°"),
    "angle_off": ("The two orientations are {angle:.3g}° apart.", "二つの姿勢のずれは {angle:.3g}° です。"),
    "reproduce": ("To see the same numbers in your own program, paste this at the start of main (and "
                  "#include <cstdio> at the top of the file):",
                  "自分のプログラムで同じ値を確かめるには、次を main の最初に貼り付けてください（ファイルの先頭に "
                  "#include <cstdio> も）："),
    "reproduce_expected": ("expected", "期待値"),
    "filmstrip_title": ("Your program, run", "あなたのプログラムを実行した画面"),
    "filmstrip_caption": ("What your program itself draws when it plays {position} and {orientation} (keys {keys} "
                          "pressed, as you would), above what the reference draws, at the same moments.",
                          "あなたのプログラム自身が {position}・{orientation} で再生したときの画面（キー {keys} を押した"
                          "状態）と、同じ時刻の参照解の画面です。"),
    "filmstrip_yours": ("Your program", "あなたのプログラム"),
    "filmstrip_reference": ("Reference", "参照解"),
    "filmstrip_nothing": ("(nothing drawn: the program had stopped)", "（描画なし：プログラムが止まっていました）"),
    "pictures_later": ("The pictures of what went wrong are being drawn: they appear here in a few seconds. The "
                       "points and the messages above are final.",
                       "間違いを示す図を描いています。数秒でここに表示されます。上の得点とメッセージはこれで確定です。"),
    "pictures_unavailable": ("The pictures could not be drawn this time. The points and the messages above are final.",
                             "今回は図を描けませんでした。上の得点とメッセージはこれで確定です。"),
    "picture_yours": ("yours", "あなたの関数"),
    "picture_reference": ("reference", "参照解"),
    "picture_top": ("top (x, z)", "上から（x, z）"),
    "picture_front": ("front (x, y)", "正面から（x, y）"),
    "picture_side": ("side (z, y)", "横から（z, y）"),
    "picture_keys": ("keys", "キー"),
    "picture_key": ("key {n}", "キー {n}"),
    "picture_angle_off": ("angle off (°)", "ずれの角度（°）"),
    "table_part": ("Part", "項目"),
    "table_points": ("Points", "得点"),
    "table_passed": ("Scenarios passed", "合格シナリオ"),
    "viewer_title": ("Your functions in motion", "あなたの関数で動くモデル"),
    "viewer_play": ("Play", "再生"),
    "viewer_largest": ("Go to the largest difference", "ずれが最大の時刻へ"),
    "viewer_reset": ("Reset the camera", "視点を元に戻す"),
    "viewer_pause": ("Pause", "一時停止"),
    "viewer_time": ("Animation time", "アニメーション時刻"),
    "viewer_method": ("Method", "補間法"),
    "viewer_legend": ("Red: your function. Blue, dashed: the reference. Drag to turn the view; scroll or pinch to zoom.",
                      "赤：あなたの関数。青（破線）：参照解。ドラッグで視点を回し、ホイールかピンチで拡大・縮小できます。"),
    "chart_path": ("{method}: the path of your function (red) and the reference's (blue, dashed), seen from above, "
                   "the front and the side; the keys are numbered. Where your path jumps at a key, its line breaks.",
                   "{method}：あなたの関数の軌跡（赤）と参照解の軌跡（青・破線）を、上・前・横から見た図です。キーには"
                   "番号を付けています。キーで軌跡が飛ぶところは線が切れています。"),
    "chart_angle": ("{method}: how many degrees your orientation is off the reference's over the animation time; "
                    "the dotted lines are the keys.",
                    "{method}：アニメーション時刻ごとの、あなたの姿勢と参照解の姿勢のずれ（度）です。点線はキーの時刻です。"),
    "viewer_no_webgl": ("This browser cannot show the 3D view (it has no WebGL); the pictures below show the same.",
                        "このブラウザーでは 3D 表示ができません（WebGL がありません）。下の図で同じ内容を確認できます。"),
    "method_compared": ("{method}: the model where your function puts it (red) over the reference's (blue), "
                        "at the moments where they differ most.",
                        "{method}：あなたの関数が置いたモデル（赤）と参照解のモデル（青）を、ずれが最も大きい時刻で"
                        "重ねて表示しています。"),
    "compile_error": ("The file did not compile. The compiler said:", "コンパイルできませんでした。コンパイラの出力："),
    "compile_error_first": ("The file did not compile. {where}{message}", "コンパイルできませんでした。{where}「{message}」"),
    "compile_error_line": ("Line {line}: ", "{line} 行目："),
    "compile_error_at": ("The file did not compile (line {line}).", "コンパイルできませんでした（{line} 行目）。"),
    "compile_error_rest": ("All the compiler's messages", "コンパイラのすべてのメッセージ"),
    "no_score_yet": ("no score yet", "まだ得点はありません"),
    "compile_error_meaning": ("What this usually means:", "このエラーのよくある原因："),
    "graded_lost": ("Points were lost in: {parts}. Each diagnosis below says what went wrong and what to try.",
                    "点が引かれた項目：{parts}。下の診断に、何が誤りで何を試すとよいかが書いてあります。"),
    "graded_notes": ("No points were lost; there are notes on: {parts}.",
                     "減点はありませんが、{parts} に指摘があります。"),
    "banner": ("{state}: {score:g} / {max_score:g}", "{state}：{score:g} / {max_score:g} 点"),
    "banner_no_score": ("{state}: no score yet", "{state}：まだ得点はありません"),
    "banner_not_graded": ("{state}: no grade", "{state}：評点はありません"),
    "details": ("Details: the scenarios, and C++ to see the same numbers", "詳細：該当するシナリオと、同じ値を確かめる C++"),
    "rejected": ("The file was not graded: {reason}", "採点できませんでした：{reason}"),
    "not_the_assignment": ("This file is not the assignment's keyframe_sample.cpp: it does not define {functions}. "
                           "Submit the template's keyframe_sample.cpp with the four tasks done, keeping every "
                           "function's name and parameters.",
                           "このファイルは課題の keyframe_sample.cpp ではありません。{functions} が定義されていません。"
                           "テンプレートの keyframe_sample.cpp に4つの課題を実装したものを、関数の名前と引数を変えずに"
                           "提出してください。"),
    "other_parameters": ("{functions}: the name is there, but not with the template's parameters. Keep them as "
                         "given: (const std::vector<Keyframe>& keys, int seg, float s).",
                         "{functions} は、名前はありますが引数がテンプレートと違います。テンプレートのまま"
                         "（const std::vector<Keyframe>& keys, int seg, float s）にしてください。"),
    "internal_error": ("The grader failed on its own (not your fault): {reason}", "採点システム側のエラーです（あなたの誤りではありません）：{reason}"),
    "not_tried_again": ("the grader stopped {attempts} times while grading this file, so it was not tried again. "
                        "Tell the course staff.",
                        "このファイルの採点中に採点システムが {attempts} 回止まったため、これ以上は採点していません。"
                        "担当の先生に知らせてください。"),
    "total": ("Total", "合計"),
    "vpl_total_title": ("Total: {score:g} / {max_score:g} points", "合計 {score:g} / {max_score:g} 点"),
    "vpl_total_stopped": (" (but your program stops when run: see below)", "（ただし、実行すると止まります。下を見てください）"),
    "vpl_total": ("Total: {score:g} / {max_score:g} points, which is {grade:g} / {grade_max:g} in this activity.",
                  "合計 {score:g} / {max_score:g} 点（この課題の評点では {grade:g} / {grade_max:g}）。"),
    "vpl_no_file": ("No keyframe_sample.cpp among the submitted files ({files}). Submit your keyframe_sample.cpp.",
                    "提出ファイル（{files}）に keyframe_sample.cpp がありません。keyframe_sample.cpp を提出してください。"),
    "vpl_secret_submitted": ("You submitted a file named as one of the teacher's grading files ({files}). That name "
                             "is kept for the teacher: remove or rename the file and submit again. This evaluation "
                             "gave no grade.",
                             "採点用に先生が使うファイルと同じ名前のファイル（{files}）が提出されています。この名前は先生専用です。"
                             "ファイルを削除するか名前を変えて、もう一度提出してください。今回の評価では点数は付きません。"),
    "vpl_no_sandbox": ("kfgrade cannot confine submitted programs on this jail server, so it does not run them. "
                       "{why}. Please tell your teacher; no grade was given.",
                       "この採点サーバーでは提出プログラムを隔離して実行できないため、kfgrade は実行しません。"
                       "{why}。先生に知らせてください。今回の評価では点数は付きません。"),
    "vpl_sandbox_chroot": ("Linux does not allow this jail's tasks the namespaces bubblewrap needs, although no "
                           "setting of the server turns them off: the VPL jail server most likely runs its tasks in "
                           "chroot mode. The teacher needs to set USE_NAMESPACE=true in /etc/vpl/vpl-jail-system.conf "
                           "and restart vpl-jail-system (a jail in a container needs them allowed by the container too)",
                           "サーバーの設定では無効になっていないのに、bubblewrap に必要な名前空間を Linux がこの採点サーバーの"
                           "課題に許可しません。VPL 採点サーバーが課題を chroot モードで実行している可能性が高いです。"
                           "先生が /etc/vpl/vpl-jail-system.conf で USE_NAMESPACE=true と設定し、vpl-jail-system を"
                           "再起動する必要があります（コンテナー内の採点サーバーでは、コンテナー側の許可も必要です）"),
    "vpl_sandbox_missing": ("bubblewrap (bwrap) is not installed on this server: the teacher needs to install it with "
                            "kfgrade's install script for jail servers",
                            "このサーバーには bubblewrap（bwrap）がインストールされていません。先生が kfgrade の採点サーバー用"
                            "インストールスクリプトで入れる必要があります"),
    "vpl_sandbox_seccomp": ("The system-call filter kfgrade confines programs with cannot be built on this server "
                            "(libseccomp): the teacher needs to run kfgrade's install script for jail servers again",
                            "kfgrade がプログラムを隔離するためのシステムコールフィルターをこのサーバーで作れません"
                            "（libseccomp）。先生が kfgrade の採点サーバー用インストールスクリプトをもう一度実行する必要が"
                            "あります"),
    "vpl_sandbox_other": ("bubblewrap could not start on this server; it said: {said}",
                          "このサーバーでは bubblewrap を起動できませんでした。bubblewrap のメッセージ：{said}"),
    "vpl_sandbox_silent": ("bubblewrap could not start on this server and said nothing about why",
                           "このサーバーでは bubblewrap を起動できませんでした。理由は表示されませんでした"),
    "vpl_sandbox_userns_off": ("Unprivileged user namespaces are turned off on this server: the teacher needs to allow "
                               "them with sysctl {setting}",
                               "このサーバーでは一般ユーザーの名前空間が無効になっています。先生が sysctl {setting} "
                               "で有効にする必要があります"),
    "vpl_jail_limit": ("The jail server's limit {setting} ({found:g}{unit}) is too small for kfgrade, which needs at "
                       "least {needed:g}{unit}. Please tell your teacher; no grade was given.",
                       "採点サーバーの制限 {setting}（{found:g}{unit}）が小さすぎます。kfgrade には少なくとも {needed:g}{unit} "
                       "が必要です。先生に知らせてください。今回の評価では点数は付きません。"),
    "vpl_too_short": ("This activity's maximum execution time ({maxtime:g} s) is too short for kfgrade, which needs "
                      "at least {needed:g} s. Please tell your teacher; no grade was given.",
                      "この課題の最大実行時間（{maxtime:g} 秒）は kfgrade には短すぎます（最低 {needed:g} 秒必要）。"
                      "先生に連絡してください。評点は付けていません。"),
    # the compile pane's one line (`kfgrade vpl-evaluate --pane`), and the evaluate script's own sentences
    # when kfgrade cannot answer at all (bundle_files/vpl_evaluate.sh, filled in by `kfgrade vpl-bundle`)
    "vpl_script_graded": ("kfgrade has graded your file; the result follows.",
                          "kfgrade がファイルを採点しました。結果は次のとおりです。"),
    "vpl_script_refused": ("kfgrade did not grade your file; the reason follows.",
                           "kfgrade はこのファイルを採点していません。理由は次のとおりです。"),
    "vpl_script_failed": ("kfgrade failed (exit status %s); please tell your teacher.",
                          "kfgrade の実行に失敗しました（終了ステータス %s）。先生に知らせてください。"),
    "vpl_script_missing": ("kfgrade is not installed on this VPL jail server; please tell your teacher.",
                           "この VPL 採点サーバーには kfgrade がインストールされていません。先生に知らせてください。"),
    "unsafe_sandbox": ("WARNING: the submission ran under rlimits only, without bubblewrap (unsafe).",
                       "警告：提出コードは bubblewrap なし、rlimit だけで実行されました（安全ではありません）。"),
    "program_output": ("Your program printed (first {size} bytes):", "プログラムの出力（先頭 {size} バイト）："),
    "all_correct": ("All correct.", "すべて正解です。"),
    "scenarios_passed": ("{passed} of {total} scenarios correct", "{total} 件中 {passed} 件正解"),
    "partial_credit": ("A part's points are shared equally by its scenarios: each correct scenario earns its share "
                       "(5 of 6 correct in a 25-point part: 20.83 points).",
                       "各項目の点数はシナリオに等分されます。正しく動いたシナリオの分だけ点が付きます"
                       "（25 点の項目で 6 件中 5 件正解なら 20.83 点）。"),
    "service_too_large": ("The upload is larger than {limit_kib} KiB. Send only your keyframe_sample.cpp.",
                          "アップロードが {limit_kib} KiB を超えています。keyframe_sample.cpp だけを送ってください。"),
    "service_no_file": ("No file was sent. Choose your keyframe_sample.cpp (form field 'file').",
                        "ファイルが送られていません。keyframe_sample.cpp を選んでください（フォームの 'file' 欄）。"),
    "service_rate_limited": ("You have submitted many times in a short while. Please try again in {seconds} s.",
                             "短い間に何度も提出されています。{seconds} 秒後にもう一度試してください。"),
    "service_database_away": ("Grading is paused for a moment: the grader's database is not answering. Your file "
                              "was not received; please send it again in {seconds} s.",
                              "採点システムのデータベースが応答しないため、採点を一時停止しています。ファイルは受け付けられて"
                              "いません。{seconds} 秒後にもう一度送ってください。"),
    "service_queue_full": ("The grader is busy: {queued} submissions are waiting. Please try again in {seconds} s.",
                           "採点が混み合っています（{queued} 件が待機中）。{seconds} 秒後にもう一度試してください。"),
    "service_bad_request": ("The request could not be read: send the file as a form upload (field 'file'; "
                            "optional fields 'lang' and 'student').",
                            "リクエストを読み取れませんでした。ファイルはフォームのアップロード（項目 file。"
                            "lang と student は任意）で送ってください。"),
    "service_bad_parameter": ("A parameter of this request is not valid: {names}.",
                              "このリクエストのパラメーターが正しくありません：{names}。"),
    "service_internal": ("The grader could not answer this request because of a fault of its own; please try again "
                         "in a moment.",
                         "採点システム側の不具合のため、このリクエストに応答できませんでした。少し待ってからもう一度"
                         "試してください。"),
    "service_http_error": ("This request cannot be answered here (HTTP {code}).",
                           "このリクエストにはここでは応答できません（HTTP {code}）。"),
    "service_not_found": ("There is no submission with this id.", "この ID の提出はありません。"),
    "service_not_done": ("This submission has not been graded yet.", "この提出はまだ採点されていません。"),
    "service_token": ("The instructor token is missing or wrong.", "教員用トークンがないか、正しくありません。"),
}

# The instructor's page (grader/service/pages/instructor.html), served with these words in it;
# it speaks the browser's language (a choice on the page changes it).
INSTRUCTOR_WORDS: dict[str, tuple[str, str]] = {
    "title": ("kfgrade: instructor", "kfgrade：教員用"),
    "heading": ("kfgrade — instructor", "kfgrade — 教員用"),
    "language": ("Language", "表示言語"),
    "token": ("Token", "トークン"),
    "open": ("Open", "開く"),
    "counts": ("Waiting {queued} · grading {running} · done {done}", "順番待ち {queued}・採点中 {running}・完了 {done}"),
    "recent": ("Recent submissions", "最近の提出"),
    "search": ("Search", "検索"),
    "search_hint": ("name, file, mistake", "氏名・ファイル・誤り"),
    "all": ("every submission, not only each student's latest", "最新以外の提出も表示"),
    "export": ("Export CSV", "CSV で保存"),
    "shown": ("{shown} of {total} shown", "{total} 件中 {shown} 件を表示"),
    "typed_names": ("Names are typed by students and not checked: each is marked as unverified.",
                    "氏名は学生が入力したもので、本人確認されていません（「未確認」と表示）。"),
    "unverified": ("unverified", "未確認"),
    "unverified_full": ("typed on the page, not checked", "ページで入力された氏名で、本人確認されていません"),
    "anonymous": ("anonymous", "匿名"),
    "col_time": ("Time", "日時"),
    "col_student": ("Student", "氏名"),
    "col_file": ("File", "ファイル"),
    "col_status": ("Status", "状態"),
    "col_score": ("Score", "得点"),
    "col_found": ("Mistakes", "誤り"),
    "col_report": ("Report", "レポート"),
    "sort_hint": ("Click a column's head to sort by it.", "列の見出しをクリックすると並べ替えます。"),
    "summary": ("Class summary", "クラスのまとめ"),
    "summary_frame": ("the class summary", "クラスのまとめ"),
    "state_queued": ("waiting", "順番待ち"),
    "state_running": ("grading", "採点中"),
    "state_done": ("done", "完了"),
    "state_failed": ("failed", "失敗"),
}


def instructor_words() -> dict[str, dict[str, str]]:
    """The instructor page's words, by language (with the status titles, as 'status_<status>')."""
    words = {lang: {key: _pick(pair, lang) for key, pair in INSTRUCTOR_WORDS.items()} for lang in LANGS}
    for lang in LANGS:
        words[lang].update({f"status_{key}": _pick(pair, lang) for key, pair in STATUS_TITLES.items()})
    return words


# The student's web page (grader/service/pages/student.html), served with these words in it.
PAGE_WORDS: dict[str, tuple[str, str]] = {
    "title": ("kfgrade: check your keyframe animation", "kfgrade：キーフレームアニメーションの自己チェック"),
    "intro": ("Upload your keyframe_sample.cpp. It is compiled and run against the reference, and you see your "
              "score, what went wrong and pictures of it. Nothing here counts as your submission in Moodle.",
              "keyframe_sample.cpp をアップロードしてください。参照解と比べてコンパイル・実行し、点数、誤りの内容、"
              "その図を表示します。ここでの提出は Moodle への提出にはなりません。"),
    "file": ("keyframe_sample.cpp:", "keyframe_sample.cpp："),
    "student": ("Student number (optional):", "学籍番号（任意）："),
    "send": ("Check", "チェックする"),
    "pictures": ("Pictures", "図"),
    "compiler": ("All the compiler's messages", "コンパイラのすべてのメッセージ"),
    "sending": ("Sending…", "送信中…"),
    "queued": ("Waiting in the queue ({n} ahead)…", "順番待ち（前に {n} 件）…"),
    "running": ("Compiling and running your program… ({n} s)", "コンパイルして実行しています…（{n} 秒）"),
    "other_language": ("This result was made in Japanese: press Check again to see it in English.",
                       "この結果は英語で作られています。日本語で見るには、もう一度「チェックする」を押してください。"),
    "failed": ("Could not send: ", "送信できませんでした："),
    "lost": ("Lost contact with the grader; retrying…", "採点サーバーと通信できません。再試行しています…"),
    "unverified": ("The student number is not checked: your teacher sees it marked as unverified, and a check "
                   "here is never a grade.",
                   "学籍番号は本人確認されません。先生には「未確認」として表示され、ここでのチェックが成績になることは"
                   "ありません。"),
}


# The class summary's words (summary.html and the summary a batch prints): the instructor's.
SUMMARY_WORDS: dict[str, tuple[str, str]] = {
    "title": ("kfgrade class summary", "kfgrade クラスのまとめ"),
    "heading": ("Class summary: {count} participants", "クラスのまとめ：{count} 名"),
    "participants": ("{count} participants", "{count} 名"),
    "scores": ("Scores (apart: not graded, and compile errors at 0)", "得点の分布（未採点とコンパイルエラー（0 点）は別）"),
    "not_graded_bar": ("not graded", "未採点"),
    "compile_error_bar": ("compile error", "コンパイルエラー"),
    "scores_line": ("scores: {bins}; not graded: {not_graded}; compile errors (0 points): {compile_errors}",
                    "得点：{bins}；未採点：{not_graded}；コンパイルエラー（0 点）：{compile_errors}"),
    "per_part": ("Per part", "課題ごと"),
    "per_part_line": ("per part: {parts}", "課題ごと：{parts}"),
    "average": ("average {average:.1f} / {max_score:g}", "平均 {average:.1f} / {max_score:g}"),
    "checks": ("{passed} of {count} pass the check (no points)", "{count} 名中 {passed} 名が確認に合格（配点なし）"),
    "students": ("Students", "学生"),
    "sort_hint": ("Click a column's head to sort by it; point at a short head for its full title.",
                  "列の見出しをクリックすると並べ替えます。短い見出しにポインターを置くと正式な名前が出ます。"),
    "col_score_full": ("Total score", "合計得点"),
    "col_found_full": ("What went wrong (point at a cell for all of it)", "見つかった誤り（セルにポインターを置くと全文）"),
    "col_pdf_full": ("The report PDF: does it quote the submitted code?", "レポート PDF：提出したコードを載せているか"),
    "col_report_full": ("The student's report, as the student sees it", "学生が見るのと同じ採点レポート"),
    "col_part_full": ("{title} ({max_score:g} points)", "{title}（{max_score:g} 点）"),
    "col_check_full": ("{title} (a check, no points)", "{title}（確認のみ、配点なし）"),
    "anonymous": ("anonymous", "匿名"),
    "col_name": ("Name", "氏名"),
    "col_id": ("ID", "番号"),
    "col_status": ("Status", "状態"),
    "col_score": ("Score", "得点"),
    "col_found": ("Mistakes", "誤り"),
    "col_pdf": ("PDF", "PDF"),
    "col_report": ("Report", "レポート"),
    "open_report": ("open", "開く"),
    "check_ok": ("✓", "✓"),
    "why_compile": ("compile error, line {line}: “{message}”", "コンパイルエラー（{line} 行目）：「{message}」"),
    "why_other_language": ("{status} (the student was told, in Japanese: “{message}”)",
                           "{status}（学生には英語で次のように表示：「{message}」）"),
    "typed_unverified": ("The names are typed on the student page and not checked.",
                         "氏名は学生ページで入力されたもので、本人確認されていません。"),
    "many_addresses": ("{name}: submitted from {count} different addresses, each a line of its own",
                       "{name}：{count} か所の異なるアドレスから提出されました（それぞれ別の行にしています）"),
    "from_address": ("{name} (from {client})", "{name}（{client} から）"),
    "check_bad": ("✗", "✗"),
    "diagnoses": ("What went wrong, and who", "見つかった誤りと該当者"),
    "diagnosis_count": ("{count} students", "{count} 名"),
    "most_common": ("most common: {found}", "多かった誤り：{found}"),
    "scenarios": ("Scenarios failed (which keys are hard)", "不合格の多いシナリオ（難しいキー）"),
    "scenario_failed": ("failed by {failed} of {count}", "{count} 名中 {failed} 名が不合格"),
    "not_graded": ("Not graded (no grade)", "採点できなかった提出（評点なし）"),
    "compile_errors": ("Did not compile (0 points)", "コンパイルできなかった提出（0 点）"),
    "compile_error_line": ("compile error (0 points): {id} {name}: {why}", "コンパイルエラー（0 点）：{id} {name}：{why}"),
    "not_graded_line": ("not graded: {id} {name}: {why}", "未採点：{id} {name}：{why}"),
    "notes": ("Notes", "注意"),
    "note_line": ("note: {note}", "注意：{note}"),
    "pairs": ("Near-identical submissions", "ほぼ同一の提出"),
    "pairs_none": ("none", "なし"),
    "pair": ("{a} and {b}: {similarity:.0%} of their own code", "{a} と {b}：自分で書いた部分の {similarity:.0%} が同じ"),
    "pair_line": ("near-identical: {a} and {b} ({similarity:.0%} of their own code)",
                  "ほぼ同一：{a} と {b}（自分で書いた部分の {similarity:.0%}）"),
    "pairs_more": ("near-identical: {count} more pairs in summary.html", "ほぼ同一：ほかに {count} 組（summary.html）"),
    "pair_shared": ("Lines both wrote (the template's left out) are marked.",
                    "二人とも書いた行（テンプレートの行を除く）に印を付けています。"),
    "pairs_unshown": ("{count} more pairs, without their files side by side:", "ほかに {count} 組（ファイルの比較は省略）："),
    "pairs_cut": ("near-identical: the comparison stopped after {seconds} s; these are the pairs it found by then",
                  "ほぼ同一：比較は {seconds} 秒で打ち切りました。それまでに見つかった組です"),
    "pairs_no_jplag": ("near-identical: not checked, JPlag is not installed (ci/setup.sh installs it)",
                       "ほぼ同一：JPlag がインストールされていないため、確認していません（ci/setup.sh でインストールできます）"),
    "pairs_no_java": ("near-identical: not checked, Java is not installed, which JPlag needs (ci/setup.sh installs it)",
                      "ほぼ同一：JPlag に必要な Java がインストールされていないため、確認していません（ci/setup.sh で"
                      "インストールできます）"),
    "pairs_jplag_failed": ("near-identical: not checked, JPlag failed ({why})",
                           "ほぼ同一：JPlag が失敗したため、確認していません（{why}）"),
    "pairs_unread": ("near-identical: JPlag could not read the file of {who}, so it was compared with no other",
                     "ほぼ同一：JPlag が {who} のファイルを読めなかったため、ほかの提出と比較していません"),
    "none": ("none", "なし"),
    "pdf_missing": ("no PDF", "PDF なし"),
    "pdf_unreadable": ("unreadable (a scan?)", "読み取れない（スキャン？）"),
    "pdf_matches": ("quotes the submitted code", "提出したコードと一致"),
    "pdf_differs": ("quotes other code", "提出と異なるコード"),
    "pdf_incomplete": ("quotes part of the changes", "変更の一部のみ"),
    "pdf_not_compared": ("no program to compare", "比べるプログラムなし"),
    "pdf_file": ("in {file}", "{file}"),
    "pdf_difference": ("{function}: line {line} of the program, “{submitted}”, reads “{quoted}” on page {page} of "
                       "{file}",
                       "{function}：プログラムの {line} 行目「{submitted}」が、{file} の {page} ページでは"
                       "「{quoted}」となっています"),
    "pdf_other": ("{file}: {status}", "{file}：{status}"),
    "pdf_missing_functions": ("not quoted: {names}", "載っていない関数：{names}"),
    "pdf_why_empty": ("empty", "空のファイル"),
    "pdf_why_too_large": ("larger than kfgrade reads", "kfgrade が読む大きさを超えている"),
    "pdf_why_too_slow": ("too long to read", "読み取りに時間がかかりすぎる"),
    "pdf_why_locked": ("locked with a password", "パスワードで保護されている"),
    "pdf_why_damaged": ("damaged, or not a PDF", "壊れている、または PDF ではない"),
    "pdf_why_no_text": ("no text in it (a scan?)", "文字がない（スキャン？）"),
    "pdf_why_no_time": ("not read: the PDFs before it took the time a submission has",
                        "読んでいない（先の PDF で 1 人分の時間を使い切った）"),
    "pdf_why_too_many": ("not read: too many PDFs", "読んでいない（PDF が多すぎる）"),
    "pdf_section": ("Report PDFs that say more than their status", "レポート PDF の詳細（相違点・複数のファイル）"),
    "pdf_line": ("report PDF with other code: {who}: {difference}", "提出と異なるレポート PDF：{who}：{difference}"),
    "pdf_lines_more": ("report PDF with other code: {count} more in summary.html",
                       "提出と異なるレポート PDF：ほかに {count} 件（summary.html）"),
}


# `kfgrade batch`: what it prints and the notes it writes (the summary's, the worksheet's, and a
# submission's own, which reach the student in the feedback file when nothing could be graded).
# Moodle's menus are named as a Moodle in that language names them: en and ja language packs
# (mod_assign viewgrading, choosegradingaction; assignfeedback_offline uploadgrades,
# ignoremodified; grades encoding, sepcomma...). assignfeedback_file's uploadzip was not found
# in a ja pack: its Japanese name here is a translation, with Moodle's English name beside it.
BATCH_WORDS: dict[str, tuple[str, str]] = {
    # intake: the download and each submission's files
    "no_such_input": ("{path} does not exist", "{path} がありません"),
    "not_a_zip": ("{what} is not a readable zip file ({error})", "{what} は読み込める zip ファイルではありません"),
    "skipped_bounds": ("{name}: skipped (the download is larger than kfgrade reads: {members} files, {mib} MiB "
                       "of sources)",
                       "{name}：読み込みませんでした（ダウンロードが kfgrade の読み込む上限、{members} ファイル・"
                       "ソース {mib} MiB を超えています）"),
    "skipped_more": ("more files skipped, for the same reason", "ほかにも同じ理由で読み込まなかったファイルがあります"),
    "zip_too_large": ("{name}: not opened (larger than {mib} MiB)", "{name}：開きませんでした（{mib} MiB を超えています）"),
    "zip_opened": ("{name}: opened the zip inside the submission", "{name}：提出物の中の zip を開きました"),
    "zip_in_zip": ("{name}: a zip inside it was not opened ({names})", "{name}：その中の zip は開きませんでした（{names}）"),
    "graded_case": ("took {chosen} as the file to grade (the name's case differs from keyframe_sample.cpp)",
                    "{chosen} を採点の対象にしました（名前の大文字・小文字が keyframe_sample.cpp と違います）"),
    "graded_copy": ("took {chosen} as the file to grade (not named keyframe_sample.cpp)",
                    "{chosen} を採点の対象にしました（名前が keyframe_sample.cpp ではありません）"),
    "graded_only": ("took {chosen}, the only .cpp file, as the file to grade (not named keyframe_sample.cpp)",
                    "ただ一つの .cpp ファイル {chosen} を採点の対象にしました（名前が keyframe_sample.cpp ではありません）"),
    "graded_several": ("several .cpp files ({names}); took {chosen} as the file to grade",
                       ".cpp ファイルが複数あります（{names}）。{chosen} を採点の対象にしました"),
    "also_submitted": ("also submitted: {names}", "ほかに提出されたファイル：{names}"),
    "no_cpp": ("no .cpp file in the submission ({names})", "提出物に .cpp ファイルがありません（{names}）"),
    "no_files": ("empty", "ファイルなし"),
    "no_submission_file": ("no keyframe_sample.cpp", "keyframe_sample.cpp がありません"),
    # the command
    "formats_usage": ("kfgrade: --formats takes {formats}", "kfgrade: --formats に指定できるのは {formats} です"),
    "cannot_read": ("kfgrade: cannot read the submissions: {error}", "kfgrade: 提出物を読み込めません：{error}"),
    "no_folders": ("kfgrade: {path} holds no Moodle submission folders or files (named "
                   "'Full Name_12345_assignsubmission_file...')",
                   "kfgrade: {path} に Moodle の提出フォルダーもファイル（「氏名_12345_assignsubmission_file…」"
                   "という名前）もありません"),
    "no_worksheet": ("kfgrade: the worksheet {path} is not a file (download it from Moodle: 'View all submissions' > "
                     "'Grading action' > 'Download grading worksheet')",
                     "kfgrade: ワークシート {path} がファイルではありません（Moodle の「すべての提出を表示する」→"
                     "「評定操作」→「評定ワークシートをダウンロードする」でダウンロードしてください）"),
    "interrupted": ("kfgrade: stopped. {done} results are stored; the same command goes on from there.",
                    "kfgrade: 中断しました。{done} 件の結果は保存済みです。同じコマンドで続きから採点できます。"),
    "swept": ("kfgrade: removed {folders} folders ({mib:.1f} MiB) that gradings killed before they ended had left in {where}",
              "kfgrade: 途中で強制終了された採点が {where} に残したフォルダを {folders} 個 ({mib:.1f} MiB) 削除しました"),
    "resuming": ("kfgrade: {count} already graded, resuming", "kfgrade: {count} 件は採点済みです。続きから採点します"),
    "progress": ("{done}/{total}  {elapsed:5.0f} s  ETA {eta:4.0f} s", "{done}/{total}  {elapsed:5.0f} 秒  残り約 {eta:4.0f} 秒"),
    "wrote": ("kfgrade: wrote {out}/grades.csv, feedback.zip, summary.html, reports/, results/{worksheet}",
              "kfgrade: {out} に grades.csv、feedback.zip、summary.html、reports/、results/{worksheet} を書きました"),
    "wrote_worksheet": (", worksheet.csv", "、worksheet.csv"),
    "teams": ("team submissions: {count} groups, each graded once; every member's worksheet row takes the group's "
              "grade",
              "グループ提出です：{count} グループをそれぞれ一度ずつ採点しました。ワークシートではメンバー全員の行に"
              "グループの評点を入れます"),
    "stray": ("not a Moodle submission, ignored: {path}", "Moodle の提出物ではないため無視しました：{path}"),
    "steps_heading": ("To put these into Moodle, in this order:", "Moodle への取り込みは次の順に行ってください："),
    "step_worksheet": ("In the assignment, 'View all submissions' > 'Grading action' > 'Upload grading worksheet': "
                       "{out}/worksheet.csv, with encoding UTF-8 and separator {separator}.",
                       "課題の「すべての提出を表示する」→「評定操作」→「評定ワークシートをアップロードする」で "
                       "{out}/worksheet.csv を選んでください（「エンコーディング」は UTF-8、区切りは「{separator}」）。"),
    "step_zip_first": ("In the assignment, 'View all submissions' > 'Grading action' > 'Upload multiple feedback "
                       "files in a zip': {out}/feedback.zip.",
                       "課題の「すべての提出を表示する」→「評定操作」→「複数のフィードバックファイルを ZIP で"
                       "アップロードする」（英語の画面では 'Upload multiple feedback files in a zip'）で "
                       "{out}/feedback.zip を選んでください。"),
    "step_zip_then": ("Then 'Grading action' > 'Upload multiple feedback files in a zip': {out}/feedback.zip.",
                      "次に「評定操作」→「複数のフィードバックファイルを ZIP でアップロードする」（英語の画面では "
                      "'Upload multiple feedback files in a zip'）で {out}/feedback.zip を選んでください。"),
    "step_order": ("If the feedback zip went first, upload the worksheet again and tick 'Allow updating records that "
                   "have been modified more recently in Moodle than in the spreadsheet.'",
                   "先にフィードバックの ZIP を取り込んだ場合は、ワークシートをもう一度アップロードし、"
                   "「スプレッドシートより最近にMoodle内のレコードが修正されている場合、更新を許可します。」に"
                   "チェックを入れてください。"),
    # the worksheet
    "sep_comma": ("comma", "カンマ"),
    "sep_semicolon": ("semicolon", "セミコロン"),
    "sep_tab": ("tab", "タブ"),
    "sep_colon": ("colon", "コロン"),
    "sheet_not_text": ("neither UTF-8, UTF-16 nor CP932 text", "UTF-8・UTF-16・CP932 のどのテキストでもありません"),
    "sheet_empty": ("empty", "空です"),
    "sheet_not_moodle": ("not a Moodle grading worksheet (its first line lacks {columns})",
                         "Moodle の評定ワークシートではありません（1 行目に {columns} がありません）"),
    "sheet_not_filled": ("{name}: {why}; not filled", "{name}：{why}。記入していません"),
    "sheet_no_group": ("{name}: the download holds team submissions but the worksheet has no Group column (download "
                       "the worksheet of the same assignment); not filled",
                       "{name}：ダウンロードはグループ提出ですが、ワークシートに「グループ」の列がありません（同じ課題の"
                       "ワークシートをダウンロードしてください）。記入していません"),
    "sheet_short_row": ("{name} line {number}: {count} columns where the header has {header}, left as it was",
                        "{name} の {number} 行目：見出しは {header} 列なのに {count} 列しかありません。そのままにしました"),
    "sheet_line": ("line {number}", "{number} 行目"),
    "sheet_two_groups": ("{identifier}: two groups are named '{group}'; left as it was",
                         "{identifier}：「{group}」という名前のグループが二つあります。そのままにしました"),
    "sheet_no_maximum": ("{pid}: no usable Maximum Grade, left as it was",
                         "{pid}：「{maximum}」が読み取れません。そのままにしました"),
    "sheet_locked": ("{pid}: the worksheet says the grade cannot be changed (locked or overridden)",
                     "{pid}：ワークシートでは評点を変更できません（ロックまたは上書きされています）"),
    "sheet_written": ("{name}: read as {encoding}, written as UTF-8; upload it with encoding UTF-8 and separator "
                      "{separator}",
                      "{name}：{encoding} として読み、UTF-8 で書きました。アップロードではエンコーディングを UTF-8、"
                      "区切りを「{separator}」にしてください"),
    "sheet_unmatched": ("{count} worksheet row(s) without a graded submission were left as they were: {rows}",
                        "採点できた提出のないワークシートの {count} 行はそのままにしました：{rows}"),
    "zip_no_group": ("feedback.zip: no report for '{name}' (students in no group): Moodle's feedback zip cannot reach "
                     "them, so give it to them by hand; the worksheet's comment does reach them",
                     "feedback.zip：「{name}」（どのグループにも属さない学生）のレポートは入れていません。Moodle の"
                     "フィードバック ZIP では届かないので、手で渡してください（ワークシートのコメントは届きます）"),
}

# `kfgrade changes`: the listing of what a student changed, for the report.
CHANGES_WORDS: dict[str, tuple[str, str]] = {
    "heading": ("The changed parts of {file}", "{file} の変更箇所"),
    "changed": ("{name} (changed, lines {first}–{last})", "{name}（変更、{first}〜{last} 行目）"),
    "added": ("{name} (added, lines {first}–{last})", "{name}（追加、{first}〜{last} 行目）"),
    "nothing": ("Nothing is changed: every definition of the file is the template's as given (comments and "
                "spacing aside).",
                "変更箇所はありません。ファイルの定義はすべて配布されたテンプレートのままです（コメントと空白は"
                "比べていません）。"),
    "count": ("{count} definitions changed or added.", "変更または追加した定義：{count} 個。"),
    "latex_preamble": ("In the report's preamble put \\usepackage{listings}; nothing else is needed, as this file "
                       "defines the style and the commands its listings use. It compiles with upLaTeX "
                       "(\\documentclass[uplatex,dvipdfmx]{jsarticle}) and with LuaLaTeX (\\documentclass{ltjsarticle}), "
                       "Japanese comments included. Then \\input this file where the listings go.",
                       "レポートのプリアンブルには \\usepackage{listings} だけを書いてください。リストが使うスタイルと"
                       "コマンドはこのファイルが定義します。upLaTeX（\\documentclass[uplatex,dvipdfmx]{jsarticle}）"
                       "でも LuaLaTeX（\\documentclass{ltjsarticle}）でも、日本語のコメントを含めて組めます。リストを置く"
                       "場所でこのファイルを \\input してください。"),
}


# `kfgrade exercises`: the 演習問題, a Moodle question bank; {fields} are filled per question.
EXERCISE_WORDS: dict[str, tuple[str, str]] = {
    "bank": ("kfgrade exercises", "キーフレームアニメーション演習問題"),
    "cat_slerp": ("Quaternions and slerp", "四元数と球面線形補間"),
    "cat_euler": ("Euler angles and the yaw wrap", "オイラー角とヨー角の折り返し"),
    "cat_bezier": ("Bézier control points", "ベジェ曲線の制御点"),
    "cat_bspline": ("B-spline basis", "Bスプラインの基底関数"),
    "cat_quaternion": ("Rotation matrix to quaternion", "回転行列と四元数"),
    "cat_hermite": ("Hermite interpolation", "エルミート補間"),
    "cat_mistakes": ("Classic mistakes", "よくある誤り"),
    # how every numerical answer is written: Moodle's qtype_numerical reads neither full-width digits,
    # a decimal comma nor the minus sign "−" (tests/moodle_numerical_question.py shows each)
    "answer_form": ("Write the answer in half-width digits, rounded to {places}, with a point (.) as the decimal "
                    "point and a hyphen (-) as the minus sign: Moodle does not read full-width digits (１２．５), a "
                    "decimal comma (12,5) or the sign − as a number. {unit}",
                    "答えは半角数字で、{places}書いてください。小数点は半角の「.」、マイナスは半角の「-」です。"
                    "全角数字（１２．５）、小数点のカンマ（12,5）、記号の「−」は、Moodle が数として読み取りません。{unit}"),
    "places_one": ("1 decimal place", "小数第 1 位まで（小数第 2 位を四捨五入して）"),
    "places": ("{n} decimal places", "小数第 {n} 位まで（小数第 {next} 位を四捨五入して）"),
    "unit_degrees": ("You may write the unit ° (or 度) after the number, or leave it out.",
                     "単位の「°」（または「度」）は、付けても付けなくてもかまいません。"),
    "unit_none": ("Write the number alone, without a unit.", "単位は付けず、数だけを書いてください。"),
    "name_slerp": ("slerp angle {n:02d} (s = {s:g})", "slerp の回転角 {n:02d}（s = {s:g}）"),
    "q_slerp": ("Key 0 has the orientation q0 = {q0} and key 1 has q1 = {q1} (quaternions as (w, x, y, z)). "
                "By how many degrees is the orientation slerp(q0, q1, s) at s = {s:g} turned from q0, when "
                "slerp takes the short way?",
                "キー0 の姿勢は q0 = {q0}、キー1 の姿勢は q1 = {q1} です（四元数を (w, x, y, z) で表します）。"
                "球面線形補間 slerp(q0, q1, s) が近回りをするとき、s = {s:g} の姿勢は q0 から何度回転した姿勢ですか。"),
    "f_slerp": ("q0·q1 = {dot:.4f} is negative, so q1 is replaced by −q1 (the same rotation: q and −q are the two "
                "solutions). Then the angle between them is θ = 2 arccos|q0·q1| = {theta:.2f}°, and slerp turns "
                "s θ = {answer:.2f}° from q0. Without the check slerp turns the long way, 360° − θ in all.",
                "q0·q1 = {dot:.4f} は負なので、q1 を −q1 に置き換えます（q と −q は同じ回転を表す共役解です）。"
                "このとき二つの姿勢のなす角は θ = 2 arccos|q0·q1| = {theta:.2f}° で、slerp は q0 から "
                "sθ = {answer:.2f}° 回転します。この確認をしないと、slerp は遠回り（全体で 360° − θ）をします。"),
    "name_yaw": ("yaw wrap {n:02d} ({a:g}° to {b:g}°, s = {s:g})", "ヨー角の折り返し {n:02d}（{a:g}° → {b:g}°、s = {s:g}）"),
    "q_yaw": ("The yaw is {a:g}° at key 0 and {b:g}° at key 1 (pitch and roll are 0). Interpolated the short way, "
              "what is the yaw at s = {s:g}? Answer in degrees, at least 0 and less than 360.",
              "キー0 のヨー角は {a:g}°、キー1 のヨー角は {b:g}° です（ピッチとロールは 0）。近い方を回るように補間すると、"
              "s = {s:g} でのヨー角は何度ですか。0 以上 360 未満の度で答えてください。"),
    "f_yaw": ("The difference {b:g}° − {a:g}° = {diff:g}° is more than 180° in size, so it goes the other way: "
              "{short:g}°. At s = {s:g} the yaw is {a:g}° + {s:g} × ({short:g}°) = {raw:.2f}°, that is {answer:.2f}°.",
              "差 {b:g}° − {a:g}° = {diff:g}° は大きさが 180° を超えるので、逆向きの {short:g}° を使います。"
              "s = {s:g} では {a:g}° + {s:g} × ({short:g}°) = {raw:.2f}°、つまり {answer:.2f}° です。"),
    "name_bezier": ("Bézier control point {n:02d} (segment {seg}, b{which})", "ベジェの制御点 {n:02d}（区間 {seg}、b{which}）"),
    "q_bezier": ("The keys are (t, x) = {keys}. Segment {seg} goes from key {seg} to key {next}. With the Hermite "
                 "tangents m = v T (v the velocity at a key: (x_(i+1) − x_(i−1)) / (t_(i+1) − t_(i−1)) inside, "
                 "one-sided at the first and last key; T the segment's duration), what is the x of the Bézier control "
                 "point b{which} of segment {seg}?",
                 "キーは (t, x) = {keys} です。区間 {seg} はキー {seg} からキー {next} までです。エルミート補間の接線を "
                 "m = vT（v はキーでの速度：内側は (x_(i+1) − x_(i−1)) / (t_(i+1) − t_(i−1))、最初と最後のキーは"
                 "片側差分。T は区間の長さ）とするとき、区間 {seg} のベジェ曲線の制御点 b{which} の x は"
                 "いくつですか。"),
    "f_bezier": ("T = {T:g}, v = {v:.4f}, so m = v T = {m:.4f}; b1 = p_i + m0 / 3 and b2 = p_(i+1) − m1 / 3 give "
                 "b{which} = {answer:.4f}.",
                 "T = {T:g}、v = {v:.4f} なので m = vT = {m:.4f} です。b1 = p_i + m0/3、b2 = p_(i+1) − m1/3 より "
                 "b{which} = {answer:.4f} です。"),
    "name_bspline": ("B-spline basis {n:02d} (B{k}, s = {s:g})", "Bスプライン基底 {n:02d}（B{k}、s = {s:g}）"),
    "q_bspline": ("A uniform cubic B-spline uses the keys' positions as control points; segment i is drawn from "
                  "P(i−1), P(i), P(i+1), P(i+2) with the weights B0(s), B1(s), B2(s), B3(s). What is the weight "
                  "B{k}(s) at s = {s:g}?",
                  "一様3次Bスプラインでは、キーの位置を制御点とし、区間 i の曲線を P(i−1), P(i), P(i+1), P(i+2) と重み "
                  "B0(s), B1(s), B2(s), B3(s) で表します。s = {s:g} での重み B{k}(s) はいくつですか。"),
    "f_bspline": ("B0 = (1 − s)³/6, B1 = (3s³ − 6s² + 4)/6, B2 = (−3s³ + 3s² + 3s + 1)/6, B3 = s³/6; the four add "
                  "up to 1. At s = {s:g}, B{k} = {answer:.4f}.",
                  "B0 = (1 − s)³/6、B1 = (3s³ − 6s² + 4)/6、B2 = (−3s³ + 3s² + 3s + 1)/6、B3 = s³/6 で、4 つの和は 1 "
                  "です。s = {s:g} では B{k} = {answer:.4f} です。"),
    "name_quaternion": ("quaternion of a matrix {n:02d} ({which})", "回転行列の四元数 {n:02d}（{which}）"),
    "which_w": ("w ≥ 0", "w ≥ 0"),
    "which_other": ("the other solution", "共役解"),
    "q_quaternion": ("The rotation matrix is M = {matrix} (rows). Of the two unit quaternions that represent it, "
                     "take q with w ≥ 0. What is {what}?",
                     "回転行列は M = {matrix}（行ごと）です。これを表す二つの単位四元数のうち w ≥ 0 のものを q とします。"
                     "{what} はいくつですか。"),
    "what_w": ("the w of q", "q の w"),
    "what_other": ("the x of the other solution, −q", "もう一方の解 −q の x"),
    "f_quaternion": ("w = √(1 + M00 + M11 + M22) / 2 = {w:.4f}; x = (M21 − M12) / (4w) = {x:.4f}. q = {q} and "
                     "−q = {negq} are the same rotation; here the answer is {answer:.4f}.",
                     "w = √(1 + M00 + M11 + M22) / 2 = {w:.4f}、x = (M21 − M12) / (4w) = {x:.4f} です。q = {q} と "
                     "−q = {negq} は同じ回転を表します。答えは {answer:.4f} です。"),
    "name_hermite": ("Hermite position {n:02d} (segment {seg}, s = {s:g})", "エルミート補間の位置 {n:02d}（区間 {seg}、s = {s:g}）"),
    "q_hermite": ("The keys are (t, x) = {keys}. With Hermite interpolation and tangents m = v T (v as in the "
                  "sample program: the central difference inside, one-sided at the ends), what is x at s = {s:g} "
                  "of segment {seg}?",
                  "キーは (t, x) = {keys} です。接線を m = vT（v はサンプルプログラムと同じく内側は中心差分、両端は"
                  "片側差分）とするエルミート補間で、区間 {seg} の s = {s:g} での x はいくつですか。"),
    "f_hermite": ("h00 = 2s³ − 3s² + 1, h10 = s³ − 2s² + s, h01 = −2s³ + 3s², h11 = s³ − s²; x = h00 p0 + h10 m0 + "
                  "h01 p1 + h11 m1 with m0 = {m0:.4f}, m1 = {m1:.4f}: x = {answer:.4f}.",
                  "h00 = 2s³ − 3s² + 1、h10 = s³ − 2s² + s、h01 = −2s³ + 3s²、h11 = s³ − s² として、"
                  "x = h00 p0 + h10 m0 + h01 p1 + h11 m1（m0 = {m0:.4f}、m1 = {m1:.4f}）= {answer:.4f} です。"),
    "mc_slerp_name": ("slerp takes the long way: the fix", "slerp が遠回りをする：正しい修正"),
    "mc_slerp_q": ("Between two keys slerp turns the long way round (nearly a full turn). Which change makes it "
                   "take the short way?", "2 つのキーの間で slerp が遠回り（ほぼ一回転）をします。近回りにするには"
                   "どう直せばよいですか。"),
    "mc_slerp_right": ("If q0·q1 < 0, replace q1 by −q1 before interpolating", "q0·q1 < 0 なら、補間の前に q1 を −q1 に置き換える"),
    "mc_slerp_conj": ("Replace q1 by its conjugate q1* (negate x, y and z)", "q1 を共役四元数 q1*（x, y, z の符号を反転）に置き換える"),
    "mc_slerp_conj_f": ("This is the conjugate q1* (x, y and z negated), not −q1, the lecture's other solution (共役解). "
                        "q1* is the inverse rotation, another orientation, while −q1 is the same rotation as q1.",
                        "これは共役四元数 q1*（x, y, z の符号を反転）で、講義の共役解 −q1 ではありません。q1* は逆向きの"
                        "回転で別の姿勢になりますが、−q1 は q1 と同じ回転を表すもう一方の解です。"),
    "mc_slerp_clamp": ("Clamp q0·q1 to [−1, 1] before acos", "acos の前に q0·q1 を [−1, 1] に収める"),
    "mc_slerp_norm": ("Normalise the result", "結果を正規化する"),
    "mc_slerp_f": ("q and −q are the same rotation, but slerp between q0 and q1 follows the arc between the two "
                   "4D points: when q0·q1 < 0 that arc is the long one. −q1 is the same key on the short arc. The "
                   "conjugate q1* is the inverse rotation, another key altogether; clamping and normalising only "
                   "keep the numbers in range.",
                   "q と −q は同じ回転ですが、slerp は 4 次元の 2 点 q0, q1 を結ぶ弧をたどるので、q0·q1 < 0 のとき"
                   "は長い方の弧になります。−q1 は同じキーを短い弧の側で表します。共役 q1* は逆回転で、別のキーに"
                   "なってしまいます。クランプや正規化は数値を範囲に収めるだけです。"),
    "mc_tangent_name": ("Why tangents are multiplied by T", "接線に T を掛ける理由"),
    "mc_tangent_q": ("In Hermite interpolation of a segment of duration T, the tangents are m = v T, where v is the "
                     "velocity at a key. Why multiply by T?",
                     "長さ T の区間のエルミート補間で、接線を m = vT（v はキーでの速度）とします。なぜ T を掛けるの"
                     "ですか。"),
    "mc_tangent_right": ("s runs from 0 to 1 over T seconds, so dp/ds = (dp/dt)(dt/ds) = v T",
                         "s は T 秒の間に 0 から 1 まで進むので dp/ds = (dp/dt)(dt/ds) = vT となるから"),
    "mc_tangent_unit": ("To make the tangent a unit vector", "接線を単位ベクトルにするため"),
    "mc_tangent_pass": ("So that the curve passes through the keys", "曲線がキーを通るようにするため"),
    "mc_tangent_time": ("To convert seconds into frames", "秒をフレーム数に換算するため"),
    "mc_tangent_f": ("The Hermite basis is written in s, not in t: the tangents it takes are derivatives with "
                     "respect to s. With t = t_i + s T, dp/ds = v T. Without T, a long segment moves too slowly at "
                     "its ends and a short one overshoots; the curve passes through the keys either way.",
                     "エルミート基底は t ではなく s の式なので、与える接線は s での微分です。t = t_i + sT より "
                     "dp/ds = vT です。T を掛けないと長い区間では両端が遅すぎ、短い区間では行き過ぎます。曲線がキーを"
                     "通ることは T があってもなくても変わりません。"),
    "mc_yaw_name": ("Interpolating the yaw from 20° to 340°", "ヨー角 20° → 340° の補間"),
    "mc_yaw_q": ("The yaw goes from 20° at one key to 340° at the next. What should the interpolation do?",
                 "あるキーでヨー角が 20°、次のキーで 340° です。補間はどうあるべきですか。"),
    "mc_yaw_right": ("Go through 0°: use the difference −40° (add or subtract 360° when it is over 180° in size)",
                     "0° を通る：差を −40° とする（差の大きさが 180° を超えたら 360° を足すか引く）"),
    "mc_yaw_long": ("Go through 180°: the difference is +320°", "180° を通る：差は +320°"),
    "mc_yaw_abs": ("Take the absolute value of the difference", "差の絶対値を使う"),
    "mc_yaw_clamp": ("Clamp both yaws to [0°, 180°]", "両方のヨー角を [0°, 180°] に収める"),
    "mc_yaw_f": ("20° and 340° are 40° apart the short way, across 0°. Interpolating the numbers as they are turns "
                 "the model 320° the long way. The fix wraps the difference into (−180°, 180°]; it must work in both "
                 "directions (340° → 20° as well).",
                 "20° と 340° は 0° をまたいで近い方に 40° 離れています。数値のまま補間するとモデルは遠回りに 320° "
                 "回ります。差を (−180°, 180°] に折り返すのが正しい修正で、逆向き（340° → 20°）でも働く必要があります。"),
    "mc_clock_name": ("Constant speed whatever the frame rate", "フレームレートによらない一定速度"),
    "mc_clock_q": ("The animation must play at the same speed on a fast and a slow computer. How should Idle "
                   "advance the animation time?",
                   "アニメーションを速いコンピュータでも遅いコンピュータでも同じ速さで再生したい。Idle はアニメーション"
                   "時刻をどう進めるべきですか。"),
    "mc_clock_right": ("By the clock time elapsed since the last frame, clamped to 0.1 s",
                       "前のフレームからの経過時間（時計）だけ進め、0.1 秒で頭打ちにする"),
    "mc_clock_frame": ("By a fixed step each frame, such as 1/60 s", "毎フレーム一定量（たとえば 1/60 秒）進める"),
    "mc_clock_total": ("By the time since the program started, unclamped", "プログラム開始からの時間をそのまま使う"),
    "mc_clock_sleep": ("By sleeping so that every frame takes 1/60 s", "毎フレーム 1/60 秒になるように sleep する"),
    "mc_clock_f": ("A fixed step per frame plays faster where frames are faster. The elapsed clock time keeps the "
                   "speed; the clamp keeps a long pause (dragging the window, a breakpoint) from jumping the "
                   "animation ahead.",
                   "毎フレーム一定量では、フレームが速い環境ほど速く再生されます。経過時間を使えば速さが保たれ、"
                   "0.1 秒の頭打ちによって長い中断（ウィンドウのドラッグやブレークポイント）の後にアニメーションが"
                   "飛ぶことを防ぎます。"),
}


def page_words() -> dict[str, dict[str, str]]:
    """The student page's words, by language (with the status titles, as 'status_<status>', and
    the phrases it shares with the reports: the sentence before a diagnosis's C++, the details'
    summary, "no score yet", what a compile error usually means, the score table's heads)."""
    words = {lang: {key: _pick(pair, lang) for key, pair in PAGE_WORDS.items()} for lang in LANGS}
    for lang in LANGS:
        words[lang].update({f"status_{key}": _pick(pair, lang) for key, pair in STATUS_TITLES.items()})
        words[lang].update(reproduce=_pick(PHRASES["reproduce"], lang), details=_pick(PHRASES["details"], lang),
                           no_score=_pick(PHRASES["no_score_yet"], lang),
                           meaning=_pick(PHRASES["compile_error_meaning"], lang))
        words[lang].update(part=_pick(PHRASES["table_part"], lang), points=_pick(PHRASES["table_points"], lang),
                           scenarios=_pick(PHRASES["table_passed"], lang))
    return words


PART_TITLES: dict[str, tuple[str, str]] = {
    "hermite": ("Hermite position interpolation", "エルミート補間（位置）"),
    "bezier": ("Bézier position interpolation", "ベジェ曲線補間（位置）"),
    "bspline": ("B-spline position interpolation", "Bスプライン補間（位置）"),
    "slerp": ("Quaternion slerp orientation", "四元数の球面線形補間（姿勢）"),
    "euler": ("Euler-angle orientation (yaw wrap)", "オイラー角補間（姿勢・ヨー角の折り返し）"),
    "linear": ("Linear position interpolation", "線形補間（位置）"),
    "playback": ("Playback at constant speed (clock, clamp, loop)", "一定速度の再生（時計・クランプ・ループ）"),
}

# The public scenarios (grader/assignments/scenarios.toml), in words, where a list names them.
SCENARIO_TITLES: dict[str, tuple[str, str]] = {
    "uniform_times": ("five keys one second apart", "1 秒おきの 5 つのキー"),
    "nonuniform_times": ("keys at uneven times", "時刻が不等間隔のキー"),
    "two_keys": ("one segment only (first and last at once)", "区間が 1 つだけ（最初の区間が最後の区間）"),
    "held_position": ("two keys at the same place", "同じ位置の 2 つのキーが続く"),
    "small_turns": ("turns under 60° between keys", "キー間の回転が 60° 未満"),
    "big_turns": ("turns of 125° to 140° between keys", "キー間の回転が 125〜140°"),
    "negative_dot": ("quaternions with a negative dot product (共役解 −q)", "内積が負の四元数（共役解 −q）"),
    "held_pose": ("two keys with the same orientation", "同じ姿勢の 2 つのキーが続く"),
    "half_turn": ("keys turned 180°", "180° 回転したキー"),
    "yaw_through_zero": ("yaw 20° to 340°, through 0°", "ヨー角 20° → 340°（0° を通る）"),
    "yaw_cross_up": ("yaw across +180°, growing", "ヨー角が増えながら +180° を越える"),
    "yaw_cross_down": ("yaw across −180°, shrinking", "ヨー角が減りながら −180° を越える"),
    "yaw_cross_both": ("yaw across ±180° one way, then back", "ヨー角が ±180° を越えて戻る"),
    "steady_60fps": ("a steady 60 frames a second", "毎秒 60 フレームで一定"),
    "irregular_steps": ("frames at uneven intervals (5 to 90 ms)", "フレーム間隔が不規則（5〜90 ms）"),
    "stall": ("a stall of 0.6 s between frames (clamp to 0.1 s)", "フレーム間が 0.6 秒止まる（0.1 秒で頭打ち）"),
    "loop": ("running past the last key (starts over)", "最後のキーを過ぎる（最初から再生）"),
    "tiny_turns": ("turns of 0.5° to 12° between keys", "キー間の回転が 0.5〜12°"),
    "near_half_turns": ("turns of 172° to 178° between keys", "キー間の回転が 172〜178°"),
    "negative_dot_mixed": ("a small turn, a held pose and turns near 180°", "小さな回転・同じ姿勢・180° 近い回転"),
    "yaw_at_half_turn": ("keys at yaw 180°, across ±180° and back, a steep pitch",
                         "ヨー角 180° のキー、±180° を越えて戻る、急なピッチ角"),
    "big_yaw_steps": ("yaw steps of 165° to 170° the short way", "近い方に 165〜170° 回るヨー角"),
    "steep_pitch": ("pitch near ±90°", "ピッチ角が ±90° 近く"),
    "slow_frames": ("a slow machine: frames 110 to 180 ms apart", "遅い PC：フレーム間隔 110〜180 ms"),
    "fast_idle": ("idle called faster than the clock (steps of 0 to 5 ms)", "時計より速く呼ばれる idle（0〜5 ms 刻み）"),
    "late_start": ("the first frame 1.5 s after start-up, the clock at 3 s", "起動の 1.5 秒後に最初のフレーム（時計は 3 秒）"),
}

# A part's name where a table's column head must be short (the full title shows on hover).
PART_SHORT_TITLES: dict[str, tuple[str, str]] = {
    "hermite": ("Hermite", "エルミート"),
    "bezier": ("Bézier", "ベジェ"),
    "bspline": ("B-spline", "Bスプライン"),
    "slerp": ("Slerp", "slerp"),
    "euler": ("Euler", "オイラー角"),
    "linear": ("Linear", "線形"),
    "playback": ("Playback", "再生"),
}


_FIELD = re.compile(r"\{(\w+)(:[^{}]*)?\}")


def fill(template: str, facts: dict) -> str:
    """Put facts into ``{name}`` / ``{name:spec}`` fields; braces of formulas (v_{i+1}) stay."""
    def one(match: re.Match) -> str:
        name, spec = match.group(1), match.group(2) or ""
        return format(facts[name], spec[1:]) if name in facts else match.group(0)

    return _FIELD.sub(one, template)


def _pick(pair: tuple[str, str], lang: str) -> str:
    return pair[LANGS.index(lang)]


def entry(code: str) -> Entry:
    """The catalogue entry of a diagnosis code: its own, or its kind's."""
    return CATALOGUE.get(code) or CATALOGUE[code.split(".", 1)[1]]


def phrase(name: str, lang: str, **facts) -> str:
    """A fixed phrase, filled in."""
    return fill(_pick(PHRASES[name], lang), facts)


def exercise_word(key: str, lang: str, **facts) -> str:
    """A word of `kfgrade exercises`, filled in."""
    return fill(_pick(EXERCISE_WORDS[key], lang), facts)


def changes_word(key: str, lang: str, **facts) -> str:
    """A word of `kfgrade changes`, filled in."""
    return fill(_pick(CHANGES_WORDS[key], lang), facts)


def batch_word(key: str, lang: str, **facts) -> str:
    """A word of `kfgrade batch` (its output, its notes), filled in."""
    return fill(_pick(BATCH_WORDS[key], lang), facts)


def summary_word(key: str, lang: str, **facts) -> str:
    """A word of the class summary, filled in."""
    return fill(_pick(SUMMARY_WORDS[key], lang), facts)


# Why a run failed (run.failure_detail's kinds), and what a signal usually means.
FAILURES: dict[str, tuple[str, str]] = {
    "timeout": ("it did not finish within {seconds} s", "{seconds} 秒以内に終わりませんでした"),
    "signal": ("it was killed by signal {number} {name}{meaning}", "シグナル {number}（{name}）で強制終了されました{meaning}"),
    "ended_early": ("it ended before the grader could call your functions (exit() while starting up?)",
                    "採点が関数を呼ぶ前にプログラムが終了しました（起動中に exit() を呼んでいませんか）"),
    "exit": ("it exited with status {status}", "終了ステータス {status} で終了しました"),
    "harness_no_window": ("the program started the main loop without creating a window",
                          "ウィンドウを作らずにメインループを始めています"),
    "harness_no_display": ("the program registered no display callback", "表示コールバックが登録されていません"),
    "harness_no_main": ("the program has no main function", "main 関数がありません"),
    "harness_main_returned": ("the program's main returned without starting glutMainLoop",
                              "main が glutMainLoop を始めずに戻りました"),
    "harness_disk_full": ("your program filled the space it may write ({mib} MiB, or as many files, in its "
                          "folder, /tmp or /dev/shm): a graded run needs no files at all",
                          "プログラムが書き込める領域（作業フォルダー、/tmp、/dev/shm のそれぞれ {mib} MiB、"
                          "またはファイル数の上限）を使い切りました。採点の実行にファイルの書き込みは要りません"),
    "harness_own": ("the grader's harness could not run this part", "採点用のハーネスがこの部分を実行できませんでした"),
    "sample_not_number": ("a value it returned could not be read back", "返された値を読み取れませんでした"),
    "samples_incomplete": ("it ended before all its values were written", "すべての値を書き出す前に終了しました"),
    "samples_malformed": ("its values came back out of order (row {row})", "返された値の並びが崩れていました（{row} 行目）"),
    "samples_too_large": ("it wrote more values than were asked for", "求めた数より多くの値を書き出しました"),
}
SIGNAL_MEANINGS: dict[str, tuple[str, str]] = {
    "SIGSEGV": ("a segmentation fault: an index out of range or a bad pointer",
                "セグメンテーション違反（配列の範囲外か不正なポインター）"),
    "SIGABRT": ("abort: an exception nobody caught, a failed assert, or out of memory",
                "abort（捕捉されない例外、assert の失敗、またはメモリ不足）"),
    "SIGFPE": ("an arithmetic error, such as an integer division by zero", "演算エラー（整数のゼロ除算など）"),
    "SIGXFSZ": ("it wrote more than {file_mb} MB of output", "{file_mb} MB を超える出力を書きました"),
    "SIGKILL": ("it was killed (memory or process limits)", "強制終了されました（メモリかプロセス数の制限）"),
    "SIGBUS": ("a bus error: a bad memory access", "バスエラー（不正なメモリアクセス）"),
    "SIGILL": ("an illegal instruction", "不正な命令"),
}
STARTING = ("while starting up, before main: ", "起動中（main より前）に")
# Where the wrong values are, when that says what to look at (diagnose_functions.pattern).
PATTERNS: dict[str, tuple[str, str]] = {
    "unit_times": ("Scenarios whose segments all last 1 s pass and the others fail: look at how each segment's "
                   "duration T enters (the tangents are multiplied by T, once).",
                   "どの区間も 1 秒のシナリオは正しく、それ以外が誤りです。区間の長さ T の扱い（接線に T を"
                   "1 回だけ掛けているか）を確認してください。"),
    "uneven_times": ("Scenarios whose keys are evenly spaced in time pass and those with uneven times fail: look at "
                     "how the key times enter the tangents (v = (p[i+1] - p[i-1]) / (t[i+1] - t[i-1])).",
                     "キーの時刻が等間隔のシナリオは正しく、不等間隔のものが誤りです。接線への時刻の入り方"
                     "（v = (p[i+1] − p[i−1]) / (t[i+1] − t[i−1])）を確認してください。"),
    "last_segment": ("Only the last segment is wrong: look at what happens at the end (the last key's tangent, or "
                     "an index past the last key that needs clamping).",
                     "最後の区間だけが誤りです。終端の扱い（最後のキーの接線、最後のキーを越える添字のクランプ）を"
                     "確認してください。"),
    "first_segment": ("Only the first segment is wrong: look at what happens at the start (the first key's tangent, "
                      "or the index -1 that needs clamping).",
                      "最初の区間だけが誤りです。始端の扱い（最初のキーの接線、添字 -1 のクランプ）を確認してください。"),
    "negative_dot": ("Only segments whose keys' quaternions have a negative dot product are wrong: look at what "
                     "the code does there (the 共役解 -q, the same orientation).",
                     "キーの四元数の内積が負の区間だけが誤りです。そこでの処理（共役解 −q：同じ姿勢を表す四元数）を"
                     "確認してください。"),
}


def pattern_text(pattern: str, lang: str) -> str:
    """Where a part's wrong values are (diagnose_functions.pattern), in words."""
    return _pick(PATTERNS[pattern], lang)


def failure_text(detail: str, lang: str) -> str:
    """A run's failure detail (run.failure_detail) in words; a detail of an unknown kind (an
    older stored result) is shown as it is."""
    kind, *pairs = detail.split("|")
    facts = dict(p.split("=", 1) for p in pairs if "=" in p)
    if kind not in FAILURES:
        return detail
    if kind == "signal":
        meaning = SIGNAL_MEANINGS.get(facts.get("name", ""))
        facts["meaning"] = ((" ({})" if lang == "en" else "：{}").format(fill(_pick(meaning, lang), facts))
                            if meaning else "")
    text = fill(_pick(FAILURES[kind], lang), facts)
    return (_pick(STARTING, lang) + text) if facts.get("starting") else text


def part_title(part_id: str, lang: str) -> str:
    """A part's title."""
    return _pick(PART_TITLES.get(part_id, (part_id, part_id)), lang)


def scenario_title(name: str, lang: str) -> str:
    """A scenario in words, with its name; a scenario the catalogue does not know (a random
    or an instructor's own) by its name alone."""
    return f"{name}（{_pick(SCENARIO_TITLES[name], lang)}）" if lang == "ja" and name in SCENARIO_TITLES else (
        f"{name} ({_pick(SCENARIO_TITLES[name], lang)})" if name in SCENARIO_TITLES else name)


def part_short_title(part_id: str, lang: str) -> str:
    """A part's name for a column head."""
    return _pick(PART_SHORT_TITLES[part_id], lang) if part_id in PART_SHORT_TITLES else part_title(part_id, lang)


def diagnosis_title(code: str, lang: str, given: str = "") -> str:
    """A diagnosis's short title in ``lang``; for a code the catalogue does not know (an older
    stored result), the title the result gave."""
    try:
        return title(code, lang)
    except (KeyError, IndexError):
        return given or code


def title(code: str, lang: str) -> str:
    """A diagnosis's short title: its own, or its kind's."""
    pair = TITLES.get(code) or TITLES[code.split(".", 1)[1]]
    return _pick(pair, lang)


def status_title(status: str, lang: str) -> str:
    """How a grading ended, in words."""
    return _pick(STATUS_TITLES.get(status, (status, status)), lang)


def what(code: str, lang: str, **facts) -> str:
    """The first sentence of a diagnosis."""
    e = entry(code)
    return fill(e.what_en if lang == "en" else e.what_ja, facts)


def hint(code: str, lang: str, **facts) -> str:
    """The hint of a diagnosis, or '' (filled in with its facts)."""
    e = entry(code)
    return fill(e.hint_en if lang == "en" else e.hint_ja, facts)
