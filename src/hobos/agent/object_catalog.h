#pragma once
// What a scavenger robot knows of the objects it is to find (HOBOS paper, "Object
// Recognition": "a database of object views is constructed by imaging the objects of interest
// from multiple viewpoints"): the views' SIFT keys, and for each view the distance it was
// taken from, so that a sighting can estimate how far the object is (a SIFT keypoint's scale
// grows as the camera comes closer: range ~ view distance x view scale / sighted scale).

#include <vector>

#include "hobos/vision/object_recognition.h"

namespace hobos::agent {

struct ObjectCatalog {
  vision::ObjectDatabase database;
  std::vector<double> view_distance_m;  // per database view: camera to the object's centre
};

}  // namespace hobos::agent
