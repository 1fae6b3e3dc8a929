/* Multi-sensor place recognition (placerec). */
// The loadable MRPT plugin: `rawlog-edit --plugins libplacerec_mrpt_plugin.so`
// or mrpt::system::loadPluginModules() dlopen()s this module, whose
// initializer registers the project's classes with MRPT's class factory.
#include <mrpt/core/initializer.h>
#include <placerec/obs/CObservationAppearance.h>

MRPT_INITIALIZER(placerec_plugin_init) { placerec::registerPlaceRecClasses(); }
