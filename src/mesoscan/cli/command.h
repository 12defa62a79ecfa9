// The command-line layer: one RunX per `mesoscan X` command. Each parses,
// validates, calls the library and returns the process exit code; errors in
// user input print one line "mesoscan X: <file or option>: <problem>".
#pragma once

#include <functional>
#include <string>

namespace CLI {
class App;
}

namespace mesoscan {

int RunDemo(int argc, char** argv);
int RunModel(int argc, char** argv);
int RunPatterns(int argc, char** argv);
int RunSimulate(int argc, char** argv);
int RunRecover(int argc, char** argv);
int RunMerge(int argc, char** argv);
int RunFilter(int argc, char** argv);
int RunSample(int argc, char** argv);
int RunEvaluate(int argc, char** argv);
int RunExperiments(int argc, char** argv);
int RunSetup(int argc, char** argv);
int RunCalibrate(int argc, char** argv);
int RunIntegrate(int argc, char** argv);
int RunCapture(int argc, char** argv);
int RunDisplay(int argc, char** argv);
int RunMeasureDisplay(int argc, char** argv);
int RunImport(int argc, char** argv);

// Dispatches argv[1] to its RunX; prints usage for none or an unknown one.
int RunMain(int argc, char** argv);

// Runs `body`, turning an InputError into one line on stderr and exit code 1.
int Guarded(const std::string& command, const std::function<int()>& body);

// The shape of every command once `app` has its options: parses argv (--help
// and option errors print as CLI11 does, with its exit code), then runs
// `body` under Guarded.
int RunParsed(const std::string& command, CLI::App* app, int argc, char** argv,
              const std::function<int()>& body);

// "640x480" -> (640, 480); throws InputError naming `option`.
void ParseSize(const std::string& text, const std::string& option, int* width,
               int* height);

}  // namespace mesoscan
