/* Multi-sensor place recognition (placerec). */
#pragma once
// The viewer's 3-D view as an MRPT OpenGL scene (no wxWidgets): the window
// shows it on MRPT's wx canvas, tests inspect it.

#include <mrpt/opengl/COpenGLScene.h>

#include "ViewerModel.h"

namespace placerec
{
/** A ground grid; the tracks TopViewOptions asks for, as lines ("odometry",
 * "optimised", "ground truth"); every frame a point coloured by its mark
 * ("frames": blue, red, green as in the top view); accepted loops as red
 * segments ("loops"), the selected loop thick ("selected loop"). */
mrpt::opengl::COpenGLScene::Ptr buildScene3D(const ViewerModel& model, const TopViewOptions& options);

}  // namespace placerec
