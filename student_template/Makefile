# Builds the sample program with freeglut: `make`, then `./keyframe_sample`.
# freeglut でビルドします。Debian/Ubuntu: sudo apt install freeglut3-dev libglm-dev
CXX ?= g++
CXXFLAGS ?= -std=c++17 -O2 -Wall -Wextra
LDLIBS = -lglut -lGLU -lGL

keyframe_sample: keyframe_sample.cpp keyframe_framework.cpp keyframe.h model_mesh.h
	$(CXX) $(CXXFLAGS) -o $@ keyframe_sample.cpp keyframe_framework.cpp $(LDLIBS)

clean:
	rm -f keyframe_sample

.PHONY: clean
