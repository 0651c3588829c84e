#pragma once
/// @file
/// The configuration of every generator in one struct (config/generators.yaml documents
/// each key), with Serialize() for the strict YAML archive and Validate().

#include <optional>
#include <string_view>

#include "contactfusion/common/config_problem.hpp"
#include "contactfusion/generators/finger_pose_generator.hpp"
#include "contactfusion/generators/force_torque_generator.hpp"
#include "contactfusion/generators/motion_support_generator.hpp"
#include "contactfusion/generators/range_generator.hpp"
#include "contactfusion/generators/tactile_generator.hpp"

namespace contactfusion::generators {

template <class Archive>
void Serialize(Archive* a, ForceTorqueConfig* c) {
  a->Visit("method", &c->method);
  a->Visit("detection_threshold", &c->detection_threshold);
  a->Visit("force_noise", &c->force_noise);
  a->Visit("torque_noise", &c->torque_noise);
  a->Visit("surface_distance", &c->surface_distance);
  a->Visit("filter_window", &c->filter_window);
  a->Visit("gravity", &c->gravity_W);
}

struct GeneratorsConfig {
  ForceTorqueConfig force_torque;
  TactileConfig tactile;
  RangeConfig range;
  FingerPoseConfig finger_pose;
  MotionSupportConfig motion_support;

  template <class Archive>
  void Serialize(Archive* a) {
    ForceTorqueSection ft{&force_torque};
    a->Visit("force_torque", &ft);
    TactileSection t{&tactile};
    a->Visit("tactile", &t);
    RangeSection r{&range};
    a->Visit("range", &r);
    FingerSection f{&finger_pose};
    a->Visit("finger_pose", &f);
    MotionSection m{&motion_support};
    a->Visit("motion_support", &m);
  }

  // Sections adapt the generators' plain config structs to the archive without making the
  // generator headers depend on it.
  struct ForceTorqueSection {
    ForceTorqueConfig* c;
    template <class A>
    void Serialize(A* a) {
      generators::Serialize(a, c);
    }
  };
  struct TactileSection {
    TactileConfig* c;
    template <class A>
    void Serialize(A* a) {
      a->Visit("threshold", &c->threshold);
    }
  };
  struct RangeSection {
    RangeConfig* c;
    template <class A>
    void Serialize(A* a) {
      a->Visit("workspace_min", &c->workspace_min);
      a->Visit("workspace_max", &c->workspace_max);
      a->Visit("robot_margin", &c->robot_margin);
      a->Visit("near_distance", &c->near_distance);
      a->Visit("lambda", &c->lambda);
      a->Visit("drop", &c->drop);
      a->Visit("stride", &c->stride);
      a->Visit("scene_point_stride", &c->scene_point_stride);
      a->Visit("object_motion", &c->object_motion);
      a->Visit("motion_radius", &c->motion_radius);
      a->Visit("motion_threshold", &c->motion_threshold);
      a->Visit("motion_boost", &c->motion_boost);
    }
  };
  struct FingerSection {
    FingerPoseConfig* c;
    template <class A>
    void Serialize(A* a) {
      a->Visit("deflection_threshold", &c->deflection_threshold);
      a->Visit("reference_window", &c->reference_window);
    }
  };
  struct MotionSection {
    MotionSupportConfig* c;
    template <class A>
    void Serialize(A* a) {
      a->Visit("window", &c->window);
      a->Visit("horizon", &c->horizon);
      a->Visit("likelihood", &c->likelihood);
      a->Visit("min_speed", &c->min_speed);
      a->Visit("max_angle_deg", &c->max_angle_deg);
    }
  };
};

/// Every out-of-range value, with dotted keys.
ConfigProblems Validate(const GeneratorsConfig& config);

}  // namespace contactfusion::generators
