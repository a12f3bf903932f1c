// The firmware's step instantiated on the flight scalars with -fno-exceptions -fno-rtti
// (firmware/CMakeLists.txt): what the Cortex-M7 build compiles, checked on every host build.
#include "firmware/flight_step.h"

template class tricert::firmware::FlightStep<float>;
template class tricert::firmware::FlightStep<double>;
