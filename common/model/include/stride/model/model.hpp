// Umbrella header of stride::model: the robot description, its workspace and the algorithms.
//
//   const auto model = stride::model::loadRobotModel(stride::model::defaultModelPath());
//   stride::model::RobotData data(model);
//   stride::model::computeAllTerms(model, data, q, v);   // then read data.H, data.nle, data.A_G
//   ... Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.nv());
//   stride::model::getFrameJacobian(model, data, model.footFrame(stride::model::Foot::kRight),
//                                   stride::model::ReferenceFrame::kWorldAligned, J);
#pragma once

#include "stride/model/algorithms.hpp"
#include "stride/model/layout.hpp"
#include "stride/model/robot_data.hpp"
#include "stride/model/robot_model.hpp"
#include "stride/model/spatial.hpp"
