// tchar.h: the narrow-character meanings, enough for _tmain and _T.
#pragma once
#define _tmain main
#define _TCHAR char
#define TCHAR char
#define _T(x) x
