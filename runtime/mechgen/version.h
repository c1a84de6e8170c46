/* The version of mechgen these runtime headers belong to: the CMake project's version
 * (project(mechgen VERSION ...) in CMakeLists.txt; the test c_abi_status_and_version fails when
 * the two differ). Each generated model's header also says which generator made it:
 * <PREFIX>_<MODEL>_GENERATOR_VERSION and its _MAJOR, _MINOR, _PATCH. */
#ifndef MECHGEN_VERSION_H
#define MECHGEN_VERSION_H

#define MECHGEN_VERSION_MAJOR 0
#define MECHGEN_VERSION_MINOR 1
#define MECHGEN_VERSION_PATCH 0
#define MECHGEN_VERSION "0.1.0"

#endif /* MECHGEN_VERSION_H */
