#pragma once
// INTERNAL to components/perception/learned: the segmenter network in libtorch.
// Include it only from this folder's .cc files (torch/torch.h is expensive).
//
// A small encoder-decoder over the 4-channel (or, with the relief, 5-channel) RGB-D input
// (segmenter_input.h):
// encoder to 1/16 (the last stage dilated), a U-Net decoder back to 1/2, and four
// heads: semantic logits (classes + background) at full resolution, and at 1/2 an
// instance-centre heatmap, centre offsets (in full-resolution pixels / kOffsetScale)
// and the visible fraction (sigmoid). The semantic head refines the upsampled 1/2
// features with a full-resolution stem over the input (model version 2): a pen or a
// key is 3-5 px wide, one or two pixels at 1/2, and its mask needs its own edges.
// Model version 3 makes that head residual: semantic logits from the wide 1/2 features
// (upsampled) plus the full-resolution correction, so the categories come from the 1/2
// features and the edges from the stem (version 2's narrow refinement named objects worse).
// Model version 4 brings the instance maps to full resolution the same way: centre and
// offsets are the 1/2 maps upsampled plus a correction from a full-resolution refinement of
// the instance features (first narrowed to c0 channels at 1/2: full resolution is where the
// time goes) with the stem's edges (the visible fraction is only upsampled). The
// small objects' pixels were merged into the object they lie on because a 1/2 cell of a 3 px
// pen mostly sees its neighbour and points at the neighbour's centre. The corrections start
// at zero, so a version-3 model warm-starts a version-4 one with the same maps (upsampled).
// Any version may widen the encoder's two deepest stages (`deep`: the 1/8 stage's width, the
// 1/16 stage's twice it; 0: 4c and 8c). They run on 1/64 and 1/256 of the pixels, so width there
// is cheap: at c = 16, deep = 96 costs about a sixth more multiply-adds than 64 (the decoder at
// 1/2 and the full-resolution heads are where the time goes).

#include <torch/torch.h>

namespace mqa::perception::net {

inline constexpr float kOffsetScale = 8.0f;

struct ConvBnReluImpl : torch::nn::Module {
  ConvBnReluImpl(int in, int out, int stride = 1, int dilation = 1);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Conv2d conv{nullptr};
  torch::nn::BatchNorm2d bn{nullptr};
};
TORCH_MODULE(ConvBnRelu);

// The 1/8 stage's width for base width c and the file's deep width (0: 4c); the 1/16 stage has
// twice it.
inline int DeepWidth(int c, int deep) { return deep > 0 ? deep : 4 * c; }

// The instance maps' resolution: input / stride (2 up to version 3, 1 from version 4).
inline int InstanceStride(int version) { return version >= 4 ? 1 : 2; }

struct SegmenterOut {
  torch::Tensor semantic;  // N x (classes + 1) x H x W, logits
  torch::Tensor centre;    // N x 1 x H/s x W/s, s = InstanceStride(version)
  torch::Tensor offset;    // N x 2 x H/s x W/s, (du, dv) / kOffsetScale
  torch::Tensor visible;   // N x 1 x H/s x W/s, in (0, 1)
};

struct SegmenterNetImpl : torch::nn::Module {
  // classes: object categories (background is extra); c: base width; version: of the model
  // file (2, 3 or 4; segmenter_io.h); in_channels: of the input encoding (4, or 5 with the
  // local relief; segmenter_input.h), read by the stem and e1a; deep: the 1/8 stage's width
  // (0: 4c).
  SegmenterNetImpl(int classes, int c, int version, int in_channels = 4, int deep = 0);
  SegmenterOut forward(const torch::Tensor& x);
  int version() const { return version_; }

  ConvBnRelu stem{nullptr};                             // 1/1
  ConvBnRelu e1a{nullptr}, e1b{nullptr};                // 1/2
  ConvBnRelu e2a{nullptr}, e2b{nullptr};                // 1/4
  ConvBnRelu e3a{nullptr}, e3b{nullptr};                // 1/8
  ConvBnRelu e4a{nullptr}, e4b{nullptr}, e4c{nullptr};  // 1/16
  ConvBnRelu d3{nullptr}, d2{nullptr}, d1{nullptr};
  ConvBnRelu head_sem{nullptr}, head_inst{nullptr}, refine{nullptr};
  torch::nn::Conv2d sem_out{nullptr}, centre_out{nullptr}, offset_out{nullptr},
      visible_out{nullptr};
  torch::nn::Conv2d sem_half{nullptr};  // version 3: logits at 1/2 from the wide features
  // Version 4: the full-resolution instance refinement and its corrections (zero at start).
  torch::nn::Conv2d inst_narrow{nullptr};  // 1 x 1, 2c -> c0, at 1/2
  ConvBnRelu refine_inst{nullptr};
  torch::nn::Conv2d centre_fine{nullptr}, offset_fine{nullptr};

 private:
  int version_ = 3;
};
TORCH_MODULE(SegmenterNet);

}  // namespace mqa::perception::net
