#pragma once
// One function per subcommand: parse argv, run the typed job, map errors to
// exit codes (see guarded_run.h).

#include "guarded_run.h"

namespace twintag::apps {

int RunSimulate(int argc, char** argv);
int RunImport(int argc, char** argv);
int RunDetect(int argc, char** argv);
int RunCalibrate(int argc, char** argv);
int RunExport(int argc, char** argv);
int RunEval(int argc, char** argv);
int RunMap(int argc, char** argv);
int RunLocalize(int argc, char** argv);
int RunSurvey(int argc, char** argv);
int RunValidate(int argc, char** argv);
int RunCoverage(int argc, char** argv);
int RunReport(int argc, char** argv);
int RunParams(int argc, char** argv);
int RunExperimentCommand(int argc, char** argv);

}  // namespace twintag::apps
