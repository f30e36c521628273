// Umbrella header: action recognition (paper §Action Recognition) — resampling, Lie-algebra and
// joint-position descriptors, the classifier R_a, dataset manifests, metrics and converters.
#pragma once

#include "liex/action/action_error.hpp"
#include "liex/action/pose_track.hpp"
#include "liex/action/resample.hpp"
#include "liex/action/temporal_pyramid.hpp"
#include "liex/action/frame_features.hpp"
#include "liex/action/descriptor.hpp"
#include "liex/action/fit_sequence.hpp"
#include "liex/action/classifier.hpp"
#include "liex/action/metrics.hpp"
#include "liex/action/confusion_plot.hpp"
#include "liex/action/manifest.hpp"
#include "liex/action/feature_set.hpp"
#include "liex/action/experiment.hpp"
#include "liex/action/datasets/conversion.hpp"
#include "liex/action/datasets/utkinect.hpp"
#include "liex/action/datasets/florence3d.hpp"
#include "liex/action/fish_motion.hpp"
#include "liex/action/fish_actions.hpp"
#include "liex/action/fish_recording.hpp"
#include "liex/action/continuous.hpp"
