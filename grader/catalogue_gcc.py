"""What g++'s most common errors mean, for a first-year student, in English and Japanese:
the catalogue's part for the compiler's messages (shown beside gcc's own words, never
instead of them). Each entry is a pattern of gcc's message (as g++ 12 words it, with ASCII
or typographic quotes) and what it usually means in this assignment's code."""

from __future__ import annotations

import re

_Q = "['\u2018\u2019`]"  # a quote as gcc prints it (LC_ALL=C or UTF-8)

# (pattern of the message after "error: ", English, Japanese); the first that matches is said
COMPILER_MESSAGES: tuple[tuple[str, str, str], ...] = (
    (r"expected (?:'[,;]' or )?" + _Q + r";" + _Q + r"|expected " + _Q + r"," + _Q + r" or " + _Q + r";" + _Q,
     "A ';' is missing where gcc points, or at the end of the line before it.",
     "gcc が示す位置か、その一つ前の行の末尾に「;」がありません。"),
    (r"expected " + _Q + r"\}" + _Q + r" at end of input",
     "A '}' is missing: some '{' is never closed. Count the braces of the function you edited last.",
     "「}」が足りません。どこかの「{」が閉じられていません。最後に編集した関数の波かっこを数えてください。"),
    (r"expected " + _Q + r"\)" + _Q,
     "A ')' is missing: the parentheses of this line do not pair up.",
     "「)」が足りません。この行のかっこの数が合っていません。"),
    (r"expected primary-expression",
     "Something is missing where a value should be: an operand left out (1 + ), or an extra symbol.",
     "値があるべき場所に何もありません（「1 + 」のように項が抜けている、余計な記号がある、など）。"),
    (r"stray " + _Q + r"\\[0-9]+" + _Q + r"|extended character .* is not valid|\\U0000(?:3000|ff|201[89cd])",
     "A full-width (zenkaku) character, often a full-width space or bracket, is in the code: retype it in "
     "half-width.",
     "コードに全角文字（全角スペースや全角のかっこなど）が入っています。半角で打ち直してください。"),
    (_Q + r"[\w:]+" + _Q + r" was not declared in this scope",
     "A name is used that does not exist here: a typo, a different capital letter (s and S), or a variable "
     "declared in another function or block.",
     "ここでは存在しない名前を使っています。つづりの誤り、大文字・小文字の違い（s と S など）、または別の関数や"
     "ブロックで宣言した変数ではないか確認してください。"),
    (r"has no member named",
     "The type has no member of that name: check the spelling against its definition (Keyframe has time, pos "
     "and ori).",
     "その型にその名前のメンバーはありません。定義とつづりを見比べてください（Keyframe のメンバーは time・pos・ori）。"),
    (r"no match for " + _Q + r"operator|invalid operands",
     "This operator does not exist for these types: in GLM, vector * int or quaternion + float is not defined. "
     "Write numbers as floats (2.0f) and check each operand's type.",
     "この型どうしにはその演算子がありません。GLM ではベクトル * int や 四元数 + float は定義されていません。"
     "数値は float（2.0f など）で書き、各項の型を確認してください。"),
    (r"too few arguments",
     "The function is called with fewer arguments than it takes: compare the call with its declaration.",
     "関数を、引数の数より少ない数で呼んでいます。呼び出しと宣言を見比べてください。"),
    (r"too many arguments",
     "The function is called with more arguments than it takes: compare the call with its declaration.",
     "関数を、引数の数より多い数で呼んでいます。呼び出しと宣言を見比べてください。"),
    (r"no matching function for call",
     "No function of that name takes these arguments: their number or types differ from every declaration.",
     "この引数を受け取る、その名前の関数がありません。引数の数か型が、どの宣言とも違います。"),
    (r"redefinition of|conflicting declaration",
     "The same name is defined twice: a function copied without deleting the old one, or a variable declared "
     "twice in one block.",
     "同じ名前が二度定義されています。古い関数を消さずに貼り付けた、同じブロックで変数を二度宣言した、などです。"),
    (r"cannot convert|could not convert|conversion from .* to non-scalar type",
     "A value of one type is used where another is needed (a glm::vec3 where a float is, a glm::quat where a "
     "glm::mat3 is): convert it (glm::mat3_cast) or use the right variable.",
     "ある型の値を、別の型が必要な場所で使っています（float に glm::vec3、glm::mat3 に glm::quat など）。"
     "変換する（glm::mat3_cast など）か、正しい変数を使ってください。"),
    (r"discards qualifiers|assignment of read-only|read-only location|read-only object|assignment of member .* in read-only",
     "The code changes something that is const: keys is passed as const, so its keyframes cannot be changed; "
     "copy the value into a local variable first.",
     "const のものを変更しようとしています。keys は const で渡されるのでキーフレームは変更できません。"
     "値をローカル変数にコピーしてから変更してください。"),
    (r"incomplete type",
     "The type is declared but not defined here: a header is missing (for glm::quat, "
     "#include <glm/gtc/quaternion.hpp>).",
     "型は宣言されていますが、定義がありません。ヘッダーが足りません（glm::quat なら "
     "#include <glm/gtc/quaternion.hpp>）。"),
    (_Q + r"[\w:]+" + _Q + r" (?:does not name a type|is not a member of)",
     "A type or function name is unknown: a typo, or a header that is not included.",
     "型名か関数名が分かりません。つづりの誤りか、必要なヘッダーのインクルード漏れです。"),
    (r"return-statement with no value",
     "The function must return a value (return p;), but this return has none.",
     "この関数は値を返す必要があります（return p; など）が、この return には値がありません。"),
    (r"return-statement with a value",
     "This function returns void, but the return gives a value.",
     "この関数の戻り値は void ですが、return に値が書かれています。"),
    (r"lvalue required",
     "Something that cannot be assigned to is on the left of '=': did you mean '==' in a comparison?",
     "「=」の左に代入できないものがあります。比較のつもりなら「==」です。"),
    (r"undefined reference to",
     "A function is declared and called but never defined (its body is missing, or its name or parameters "
     "differ from the declaration).",
     "関数が宣言・呼び出しされていますが、定義（本体）がありません。名前か引数が宣言と違っていないか確認してください。"),
)

_COMPILED = tuple((re.compile(p), en, ja) for p, en, ja in COMPILER_MESSAGES)


def explain(message: str, lang: str) -> str:
    """What one of gcc's error messages (the words after "error: ") usually means, or '' if it
    is none of the common ones. Only the first error is explained: a later one is often a
    consequence of it."""
    for pattern, en, ja in _COMPILED:
        if pattern.search(message):
            return ja if lang == "ja" else en
    return ""
