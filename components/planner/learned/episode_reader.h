#pragma once
// Episodes for the learned planner, read from a dataset directory (simulation/dataset/FORMAT.md)
// without torch: the question text, the oracle's actions (training targets only) and the
// frames' RGB-D pictures, downsampled into the learner's image input.
//
// The learner's inputs are only what the robot has: the frame (rgb, depth), the question text
// and its own previous actions, and (question channels) what the detector reported in the
// frame. The truth of a frame is read only as the ground-truth detector's output (SeenBox).

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mqa::planner::learned {

inline constexpr int kGridCells = 28;  // push grid: 28 x 28 cells of 8 px
inline constexpr int kDirections = 8;  // direction d points along 45 d degrees in (u, v)
inline constexpr int kStopClass = 8;   // the direction head's ninth class
inline constexpr int kDirectionClasses = kDirections + 1;
inline constexpr int kImageChannels = 4;  // R, G, B, height above the floor

struct PlannerAction {
  int grid_x = 0;     // 0..27
  int grid_y = 0;     // 0..27
  int direction = 0;  // 0..7
  bool stop = false;
  // The direction head's class: the direction, or kStopClass.
  int DirectionClass() const { return stop ? kStopClass : direction; }
};

// One object as the detector reports it in a frame: its category, its box (pixels of the
// camera image, x y w h) and its estimated visible fraction. At run time these are the scene
// graph's nodes detected in the frame (whatever the perception backend); in a dataset they are
// what the ground-truth backend reports: every object with a visible pixel, from the frame's
// truth (the stand-in for a detector during training, as the detector's own labels are).
struct SeenBox {
  std::string category;
  int x = 0, y = 0, w = 0, h = 0;
  double visible_fraction = 0;
};

// The question channels (a model with PlannerModelConfig::question_channels = 3 appends them
// to the frame's four): the boxes of the question's first object (value: visible fraction),
// of its second (the reference of SPATIAL_YESNO; zero otherwise), and of every object (value:
// 1 - visible fraction: where things are covered). Maxima where boxes overlap. The paper's
// learner has only the frame; without these ours never learnt to push at frame 0 (README).
inline constexpr int kQuestionChannels = 3;
inline constexpr int kCameraImagePx = 224;  // the camera's image side (setup::kImagePx)
// kQuestionChannels x size x size floats, channel-major; boxes in pixels of an image_px-wide
// square image (224).
std::vector<float> QuestionChannels(const std::vector<SeenBox>& boxes, const std::string& a,
                                    const std::string& b, int image_px, int size);

struct PlannerEpisode {
  std::string id;         // "s000012_q3"
  std::string dir;        // DIR/episodes/<id>
  std::string scene_key;  // DIR + "#" + scene index: the unit of the validation split
  std::string question_type;
  std::string question_text;
  std::vector<std::string> rgb_paths;    // frame k
  std::vector<std::string> depth_paths;  // frame k
  std::vector<PlannerAction> actions;    // action k follows frame k; the last one is a stop
  std::string question_a;                // the program's arguments (question.args)
  std::string question_b;
  std::vector<std::vector<SeenBox>> boxes;  // frame k's detections (ground-truth backend)
};

// Every whole episode of DIR (DIR/episodes/*/episode.json, sorted by id; ".tmp-*" skipped).
// Throws std::invalid_argument naming the directory when it does not exist or holds no
// episode, std::runtime_error naming the file for a corrupt episode.json.
std::vector<PlannerEpisode> ReadPlannerEpisodes(const std::string& data_dir);
// Several directories, concatenated in the order given.
std::vector<PlannerEpisode> ReadPlannerEpisodes(const std::vector<std::string>& data_dirs);
// "a,b,c" -> {"a", "b", "c"} (empty parts dropped).
std::vector<std::string> SplitCommaList(const std::string& list);

// The learner's image input: kImageChannels x size x size floats, channel-major:
// R, G, B scaled to [-0.5, 0.5] and the height above the bin floor (1 m - depth, x 5;
// 0 where there is no return), each resized with area averaging.
// rgb: CV_8UC3 in RGB order; depth_m: CV_32FC1 metres along the optical axis.
std::vector<float> FrameFeatures(const cv::Mat& rgb, const cv::Mat& depth_m, int size);
// The same from the dataset's PNGs (rgb_k.png, depth_k.png in millimetres); throws
// std::runtime_error naming the file when one is missing or unreadable.
std::vector<float> LoadFrameFeatures(const std::string& rgb_path, const std::string& depth_path,
                                     int size);

}  // namespace mqa::planner::learned
