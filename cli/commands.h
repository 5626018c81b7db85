#pragma once
// The commands of locshade-replay (main.cpp picks one from argv[1]).
namespace locshade::cli {

// locshade-replay STROKES SCENE [options]
int runReplayCommand(int argc, char** argv);
// locshade-replay info SCENE [options]; argv[0] is "info".
int runInfoCommand(int argc, char** argv);
// locshade-replay pick SCENE --frame F --screen U,V [options]; argv[0] is "pick".
int runPickCommand(int argc, char** argv);
// locshade-replay assemble DIR [options]; argv[0] is "assemble".
int runAssembleCommand(int argc, char** argv);
// locshade-replay compare GOLDEN_DIR RUN_DIR [options]; argv[0] is "compare".
int runCompareCommand(int argc, char** argv);

}  // namespace locshade::cli
