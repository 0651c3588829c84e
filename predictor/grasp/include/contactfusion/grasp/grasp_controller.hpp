#pragma once
/// @file
/// A contact-driven grasp primitive for a standing object (predictor/grasp/README.md "Rules"):
/// approach along the believed pose with the fingers open; on a reported contact, find from
/// where it is on the hand which side the object is on, back off, shift toward it and
/// re-approach; close when the object is felt centred (or nowhere else to go); then lift and
/// hold. It sees only what a real controller sees: the palm's measured pose, the fingers'
/// measured angles and the service's contacts — never the ground truth. Runs at the F/T rate;
/// no allocation per step once the first contact has been recorded.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "contactfusion/prediction/contact_attribution.hpp"

namespace contactfusion::grasp {

/// One finger: its actuated joint closes toward positive angles; its coupled (passive) joint
/// is commanded `coupling` × the actuated one's angle.
struct FingerConfig {
  std::string joint;
  std::string coupled;       ///< "" for none
  double coupling{0.5};
  double squeeze{1.0};       ///< N·m the finger presses with once it is stopped by the object

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("joint", &joint);
    a->Visit("coupled", &coupled);
    a->Visit("coupling", &coupling);
    a->Visit("squeeze", &squeeze);
  }
};

/// The primitive's parameters (config/scenarios/grasp_bottle.yaml documents each; the defaults
/// fit the built-in three-finger hand).
struct GraspControllerConfig {
  std::string palm_link{"palm"};
  /// The grasp point in the palm link: between the fingers at the palm face. Its axis is the
  /// palm link's z (the approach); the fingers close along the palm's x.
  Eigen::Vector3d grasp_point{-0.007, 0, 0.07};
  /// m beyond the grasp point along the approach: a contact no deeper is on the palm side
  /// (palm, knuckles), a deeper one on a finger.
  double palm_depth{0.035};
  /// m: a correction smaller than this is not made (the open fingers take the object in).
  double centred{0.02};
  /// m: a palm-side contact further than this off the grasp axis is at the edge of the palm
  /// side: the object's axis is about there, or further — correct by it.
  double palm_centred{0.025};
  double speed{0.02};       ///< m/s of the guarded approach
  double move_speed{0.04};  ///< m/s of a correction (backing off and shifting, in free space)
  double standoff{0.06};    ///< m before the believed front where the approach starts
  double overshoot{0.03};   ///< m past the believed front: nothing felt by then, close there
  /// m along the approach from the believed front where the open-loop grasp closes (a centred
  /// object is first felt about there: the open fingers reach in front of the palm).
  double grasp_depth{-0.02};
  double back_off{0.02};    ///< m backed off before a correction
  int max_corrections{3};   ///< then the next contact closes the hand where it is
  std::vector<FingerConfig> fingers;
  double open{-1.0};        ///< rad of every actuated finger joint during the approach
  double closed{2.0};       ///< rad: the most a finger is commanded to close
  double close_speed{1.5};  ///< rad/s
  /// N·m/rad of the fingers' position controllers (the squeeze is a lag of squeeze / this).
  double finger_stiffness{5.0};
  double close_time{1.0};   ///< s of closing before the lift
  double lift{0.05};        ///< m
  double lift_time{2.0};    ///< s
  double hold_time{2.0};    ///< s held up at the end
  /// 1/s: the lift's height error (measured palm vs wanted) is integrated at this rate, so
  /// the object's weight on a compliant arm does not leave the lift short.
  double lift_gain{2.0};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("palm_link", &palm_link);
    a->Visit("grasp_point", &grasp_point);
    a->Visit("palm_depth", &palm_depth);
    a->Visit("centred", &centred);
    a->Visit("palm_centred", &palm_centred);
    a->Visit("speed", &speed);
    a->Visit("move_speed", &move_speed);
    a->Visit("standoff", &standoff);
    a->Visit("overshoot", &overshoot);
    a->Visit("grasp_depth", &grasp_depth);
    a->Visit("back_off", &back_off);
    a->Visit("max_corrections", &max_corrections);
    a->Visit("fingers", &fingers);
    a->Visit("open", &open);
    a->Visit("closed", &closed);
    a->Visit("close_speed", &close_speed);
    a->Visit("finger_stiffness", &finger_stiffness);
    a->Visit("close_time", &close_time);
    a->Visit("lift", &lift);
    a->Visit("lift_time", &lift_time);
    a->Visit("hold_time", &hold_time);
    a->Visit("lift_gain", &lift_gain);
  }
};

/// @throws Error naming `where` and the key of a parameter out of range.
void ValidateGraspControllerConfig(const GraspControllerConfig& c, const std::string& where);

/// What the controller believes of the object (a standing, roughly round one).
struct GraspTarget {
  Eigen::Vector3d centre_W{Eigen::Vector3d::Zero()};  ///< on its vertical axis, at the grasp height
  double radius{0.03};                                ///< m, horizontal
  Eigen::Vector3d approach_W{Eigen::Vector3d::UnitX()};  ///< horizontal unit direction of the approach
};

enum class GraspPhase { kApproach, kCorrect, kClose, kLift, kHold, kDone };
const char* PhaseName(GraspPhase p);

/// A contact the controller acted on.
struct ActedContact {
  double t{0};                                   ///< s
  Eigen::Vector3d p_W{Eigen::Vector3d::Zero()};  ///< where the service reported it
  bool on_palm_side{false};                      ///< else on a finger
  double lateral{0};                             ///< m from the grasp axis along the closing direction
  double shift{0};                               ///< m: the correction it asked for (0: it closed the hand)
  bool real{false};  ///< filled by a caller that knows the truth (a simulation): was the hand touching anything
};

/// What the controller commands: the palm link's pose and each finger's joints.
struct GraspCommand {
  Eigen::Isometry3d X_WP{Eigen::Isometry3d::Identity()};
  std::vector<double> actuated;  ///< per config.fingers
  std::vector<double> coupled;   ///< per config.fingers (0 where none)
  GraspPhase phase{GraspPhase::kApproach};
};

class GraspController {
 public:
  /// `use_contacts` false is the open-loop baseline: it ignores every contact and closes at the
  /// believed pose. @throws Error for an invalid config or target.
  GraspController(const GraspControllerConfig& config, const GraspTarget& target, bool use_contacts);

  /// Where the approach starts (put the robot there, fingers open, before the first Step).
  const GraspCommand& Start() const { return command_; }

  /// One step at time `t` (s, increasing): the palm link's measured pose, the actuated
  /// finger joints' measured angles (per config.fingers) and the latest cycle's contacts.
  const GraspCommand& Step(double t, const Eigen::Isometry3d& X_WP_measured, const std::vector<double>& finger_angles,
                           const std::vector<predictor::AttributedContact>& contacts);

  GraspPhase phase() const { return command_.phase; }
  int corrections() const { return corrections_; }
  const std::vector<ActedContact>& acted() const { return acted_; }
  double closing_since() const { return close_t_; }  ///< s; < 0 before the hand closes
  double lift_since() const { return lift_t_; }       ///< s; < 0 before the lift
  /// The grasp point commanded (world), for plots.
  const Eigen::Vector3d& grasp_point_W() const { return g_; }

 private:
  Eigen::Isometry3d PalmAt(const Eigen::Vector3d& g_W) const;
  void Close(double t, const Eigen::Isometry3d& X_WP_measured);
  /// Acts on the contacts that are on the hand now (none: false, nothing done).
  bool ActOn(double t, const Eigen::Isometry3d& X_WP_measured, const std::vector<predictor::AttributedContact>& contacts);

  GraspControllerConfig config_;
  GraspTarget target_;
  bool use_contacts_;
  Eigen::Matrix3d R_WP_;               // the palm's orientation throughout
  Eigen::Vector3d d_, lateral_;        // approach and closing directions (world)
  Eigen::Vector3d g_;                  // the commanded grasp point
  Eigen::Vector3d from_, to_;          // the current straight move of the grasp point
  Eigen::Vector3d end_;                // where the approach ends (closing there when nothing is felt)
  double along_{0}, length_{0}, speed_{0};
  double last_t_{-1}, phase_t_{0}, close_t_{-1}, lift_t_{-1};
  double lift_bias_{0};
  int corrections_{0};
  std::vector<ActedContact> acted_;
  GraspCommand command_;
};

}  // namespace contactfusion::grasp
