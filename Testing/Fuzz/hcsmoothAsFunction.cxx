// hcsmooth's main() as the function hcsmoothMain(), for the fork server of the fuzzer
// (hcsmoothForkServer.cxx): the very same source as the hcsmooth executable, not a copy.
#define main hcsmoothMain
#include "hcsmooth.cxx"
