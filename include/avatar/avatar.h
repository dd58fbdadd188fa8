// Umbrella header of the avatar library: #include <avatar/avatar.h> and link avatar::avatar.
#pragma once

#include "avatar/version.h"
#include "avatar/vdb/avatar.h"
#include "avatar/vdb/avatar_builders.h"
#include "avatar/vdb/avatar_io.h"
#include "avatar/vdb/morphology_io.h"
#include "avatar/vdb/level_set_mesh.h"
#include "avatar/vdb/mesh_io.h"
#include "avatar/vdb/shape/sand_grains.h"

#include "avatar/dem/analysis/sequence_analysis.h"
#include "avatar/dem/scene.h"
#include "avatar/imaging/grain_tracking.h"
#include "avatar/imaging/image_contacts.h"
#include "avatar/imaging/labels_to_avatars.h"
#include "avatar/imaging/scan_to_avatars.h"
#include "avatar/imaging/synthetic_scan.h"
#include "avatar/imaging/volume_io.h"
