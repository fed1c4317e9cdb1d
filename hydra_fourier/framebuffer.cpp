#include "framebuffer.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "mese.h"

namespace hf::fourier {

CoeffFramebuffer::CoeffFramebuffer(int width, int height, int n) : w_(width), h_(height), n_(n) {
  if (width < 0 || height < 0 || n < 1 || n > kMaxCoeffs)
    throw FourierError("CoeffFramebuffer: bad dimensions");
  data_.assign(size_t(n + 1) * pixelCount(), 0.0f);
}

CoeffFramebuffer::CoeffFramebuffer(int width, int height, int n, Uninitialized) : w_(width), h_(height), n_(n) {
  if (width < 0 || height < 0 || n < 1 || n > kMaxCoeffs)
    throw FourierError("CoeffFramebuffer: bad dimensions");
  data_.resize(size_t(n + 1) * pixelCount());  // default-initialised: unset
}

void CoeffFramebuffer::merge(const CoeffFramebuffer& o) {
  if (o.w_ != w_ || o.h_ != h_ || o.n_ != n_)
    throw FourierError("CoeffFramebuffer::merge: buffers differ in size");
  for (size_t i = 0; i < data_.size(); ++i) data_[i] += o.data_[i];
}

void CoeffFramebuffer::clear() { std::fill(data_.begin(), data_.end(), 0.0f); }

CoeffsD CoeffFramebuffer::pixelD(int x, int y) const {
  const size_t p = size_t(y) * w_ + x, stride = pixelCount();
  CoeffsD c(n_);
  const double wsum = data_[n_ * stride + p];
  if (!(wsum > 0)) return c;
  for (int k = 0; k < n_; ++k) c.c[k] = data_[k * stride + p] / wsum;
  return c;
}

Coeffs CoeffFramebuffer::pixel(int x, int y) const { return pixelD(x, y).cast<float>(); }

std::vector<float> CoeffFramebuffer::toXYZ(const ColorMatcher& cm, ColorMethod method, MeseCounts* mese) const {
  std::vector<float> out(3 * pixelCount(), 0.0f);
  std::unique_ptr<LinearColor> linear;
  if (isLinearMethod(method)) linear = std::make_unique<LinearColor>(linearColor(cm, method, n_));
  toXYZRows(cm, method, nullptr, 0, h_, out.data(), mese, linear.get());
  return out;
}

void CoeffFramebuffer::toXYZRows(const ColorMatcher& cm, ColorMethod method, const CosineLut* lut, int y0, int y1,
                                 float* out, MeseCounts* mese, const LinearColor* linear) const {
  if (linear && (linear->method != method || linear->n != n_))
    throw FourierError("CoeffFramebuffer::toXYZRows: the linear colour matrix is for another method or size");
  const size_t stride = pixelCount();
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < w_; ++x) {
      const CoeffsD c = pixelD(x, y);
      XYZ v;
      if (linear) {
        v = linear->apply(c);
      } else {
        switch (method) {
          case ColorMethod::Series: v = cm.xyzSeries(c); break;
          case ColorMethod::Lut: v = lut->xyz(c); break;
          case ColorMethod::Zeroth: v = cm.xyzZeroth(c); break;
          case ColorMethod::Mese: {
            MeseOutcome o;
            double beta = 0;
            v = cm.xyzMese(c, &o, &beta);
            if (mese && data_[n_ * stride + size_t(y) * w_ + x] > 0) {
              bool any = false;
              for (int k = 0; k < c.n; ++k) any = any || c.c[k] != 0;
              if (any) mese->add(o, beta);
              else ++mese->empty;
            }
            break;
          }
        }
      }
      float* o = out + 3 * (size_t(y) * w_ + x);
      o[0] = std::isfinite(v.x) ? float(v.x) : 0.0f;
      o[1] = std::isfinite(v.y) ? float(v.y) : 0.0f;
      o[2] = std::isfinite(v.z) ? float(v.z) : 0.0f;
    }
}

}  // namespace hf::fourier
