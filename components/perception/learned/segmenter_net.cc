#include "components/perception/learned/segmenter_net.h"

#include <algorithm>

namespace mqa::perception::net {

namespace F = torch::nn::functional;

ConvBnReluImpl::ConvBnReluImpl(int in, int out, int stride, int dilation) {
  conv = register_module("conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3)
                                                       .stride(stride)
                                                       .padding(dilation)
                                                       .dilation(dilation)
                                                       .bias(false)));
  bn = register_module("bn", torch::nn::BatchNorm2d(out));
}

torch::Tensor ConvBnReluImpl::forward(const torch::Tensor& x) {
  return torch::relu(bn->forward(conv->forward(x)));
}

SegmenterNetImpl::SegmenterNetImpl(int classes, int c, int version, int in_channels, int deep)
    : version_(version) {
  const bool residual_semantic = version >= 3;
  const int c0 = std::max(8, c / 2);  // width of the full-resolution stem
  stem = register_module("stem", ConvBnRelu(in_channels, c0));
  e1a = register_module("e1a", ConvBnRelu(in_channels, c, 2));
  e1b = register_module("e1b", ConvBnRelu(c, c));
  e2a = register_module("e2a", ConvBnRelu(c, 2 * c, 2));
  e2b = register_module("e2b", ConvBnRelu(2 * c, 2 * c));
  const int c3 = DeepWidth(c, deep), c4 = 2 * c3;  // the two deepest stages
  e3a = register_module("e3a", ConvBnRelu(2 * c, c3, 2));
  e3b = register_module("e3b", ConvBnRelu(c3, c3));
  e4a = register_module("e4a", ConvBnRelu(c3, c4, 2));
  e4b = register_module("e4b", ConvBnRelu(c4, c4, 1, 2));
  e4c = register_module("e4c", ConvBnRelu(c4, c4, 1, 4));
  d3 = register_module("d3", ConvBnRelu(c4 + c3, 4 * c));
  d2 = register_module("d2", ConvBnRelu(4 * c + 2 * c, 3 * c));
  d1 = register_module("d1", ConvBnRelu(3 * c + c, 2 * c));
  head_sem = register_module("head_sem", ConvBnRelu(2 * c, 2 * c));
  head_inst = register_module("head_inst", ConvBnRelu(2 * c, 2 * c));
  // Full resolution is 4x the pixels of 1/2: the refinement stays narrow (c0 channels).
  refine = register_module("refine", ConvBnRelu(2 * c + c0, c0));
  sem_out =
      register_module("sem_out", torch::nn::Conv2d(torch::nn::Conv2dOptions(c0, classes + 1, 1)));
  if (residual_semantic) {
    sem_half = register_module("sem_half",
                               torch::nn::Conv2d(torch::nn::Conv2dOptions(2 * c, classes + 1, 1)));
  }
  centre_out =
      register_module("centre_out", torch::nn::Conv2d(torch::nn::Conv2dOptions(2 * c, 1, 1)));
  offset_out =
      register_module("offset_out", torch::nn::Conv2d(torch::nn::Conv2dOptions(2 * c, 2, 1)));
  visible_out =
      register_module("visible_out", torch::nn::Conv2d(torch::nn::Conv2dOptions(2 * c, 1, 1)));
  if (version >= 4) {
    inst_narrow =
        register_module("inst_narrow", torch::nn::Conv2d(torch::nn::Conv2dOptions(2 * c, c0, 1)));
    refine_inst = register_module("refine_inst", ConvBnRelu(2 * c0, c0));
    centre_fine =
        register_module("centre_fine", torch::nn::Conv2d(torch::nn::Conv2dOptions(c0, 1, 1)));
    offset_fine =
        register_module("offset_fine", torch::nn::Conv2d(torch::nn::Conv2dOptions(c0, 2, 1)));
    // The corrections start at zero: the maps are the 1/2 ones upsampled.
    torch::NoGradGuard no_grad;
    for (torch::nn::Conv2d* fine : {&centre_fine, &offset_fine}) {
      (*fine)->weight.zero_();
      (*fine)->bias.zero_();
    }
  }
}

namespace {

torch::Tensor UpTo(const torch::Tensor& x, const torch::Tensor& like) {
  return F::interpolate(x, F::InterpolateFuncOptions()
                               .size(std::vector<int64_t>{like.size(2), like.size(3)})
                               .mode(torch::kBilinear)
                               .align_corners(false));
}

}  // namespace

SegmenterOut SegmenterNetImpl::forward(const torch::Tensor& x) {
  // Encoder.
  const torch::Tensor s1 = e1b->forward(e1a->forward(x));
  const torch::Tensor s2 = e2b->forward(e2a->forward(s1));
  const torch::Tensor s3 = e3b->forward(e3a->forward(s2));
  const torch::Tensor s4 = e4c->forward(e4b->forward(e4a->forward(s3)));
  // Decoder back to 1/2 with skips.
  torch::Tensor y = d3->forward(torch::cat({UpTo(s4, s3), s3}, 1));
  y = d2->forward(torch::cat({UpTo(y, s2), s2}, 1));
  y = d1->forward(torch::cat({UpTo(y, s1), s1}, 1));
  // Heads.
  const torch::Tensor hs = head_sem->forward(y);
  const torch::Tensor hi = head_inst->forward(y);
  SegmenterOut out;
  // Semantic at full resolution: the 1/2 features upsampled, refined with the stem's edges.
  const torch::Tensor edges = stem->forward(x);
  out.semantic = sem_out->forward(refine->forward(torch::cat({UpTo(hs, x), edges}, 1)));
  // Version 3: plus the wide features' own logits, upsampled (the refinement corrects them).
  if (sem_half) out.semantic = out.semantic + UpTo(sem_half->forward(hs), x);
  if (version_ < 4) {
    out.centre = centre_out->forward(hi);
    out.offset = offset_out->forward(hi);
    out.visible = torch::sigmoid(visible_out->forward(hi));
    return out;
  }
  // Version 4: the instance maps at full resolution, the 1/2 ones upsampled plus corrections.
  const torch::Tensor fine =
      refine_inst->forward(torch::cat({UpTo(inst_narrow->forward(hi), x), edges}, 1));
  out.centre = UpTo(centre_out->forward(hi), x) + centre_fine->forward(fine);
  out.offset = UpTo(offset_out->forward(hi), x) + offset_fine->forward(fine);
  out.visible = torch::sigmoid(UpTo(visible_out->forward(hi), x));
  return out;
}

}  // namespace mqa::perception::net
