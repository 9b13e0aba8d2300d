// pch.h: the precompiled header of a Visual Studio project; empty here.
