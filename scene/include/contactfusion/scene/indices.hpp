#pragma once
/// @file
/// Typed indices of the scene: a link of the robot model (into RobotModel::links(),
/// KinematicsData::X_WL) and an object of the mirror (into SceneMirror::objects()).

#include "contactfusion/common/identifier.hpp"

namespace contactfusion::scene {

struct LinkTag;
struct ObjectTag;
using LinkIndex = TypeSafeIndex<LinkTag>;
using ObjectIndex = TypeSafeIndex<ObjectTag>;

}  // namespace contactfusion::scene
