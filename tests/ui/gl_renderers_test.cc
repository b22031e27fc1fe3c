// The GL renderers against a real (hidden, offscreen) GL 3.3 core context.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "engine/core/error.h"
#include "ui/gl.h"
#include "ui/gl_window.h"
#include "ui/line_renderer.h"
#include "ui/render_target.h"
#include "ui/shader_program.h"
#include "ui/shaders_embedded.h"
#include "ui/video_texture.h"

namespace panopose::ui {
namespace {

class GlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WindowOptions o;
    o.visible = false;
    o.width = 64;
    o.height = 64;
    window_ = std::make_unique<GlWindow>(o);
  }
  void TearDown() override { window_.reset(); }
  std::unique_ptr<GlWindow> window_;
};

TEST_F(GlTest, EveryEmbeddedShaderCompilesAndLinks) {
  int n = 0;
  for (const auto& s : shaders::kEmbeddedShaders) {
    EXPECT_NE(std::string(s.source).find("#version 330 core"), std::string::npos) << s.name;
    ++n;
  }
  EXPECT_EQ(n, 4);
  EXPECT_NO_THROW(ShaderProgram("lines.vert", "lines.frag"));
  EXPECT_NO_THROW(ShaderProgram("textured_quad.vert", "textured_quad.frag"));
  EXPECT_THROW(ShaderProgram("nope.vert", "lines.frag"), Error);
}

TEST_F(GlTest, VideoTextureRollWrapsAroundTheSeam) {
  cv::Mat frame(32, 64, CV_8UC3);
  frame.colRange(0, 32).setTo(cv::Scalar(0, 0, 255));   // left half red (BGR)
  frame.colRange(32, 64).setTo(cv::Scalar(255, 0, 0));  // right half blue
  VideoTexture tex;
  tex.Upload(frame);
  EXPECT_EQ(tex.width(), 64);
  RenderTarget target;
  target.Resize(64, 32);
  for (float roll : {0.f, 0.5f}) {
    target.Bind();
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    tex.Draw(roll);
    target.Unbind();
    const cv::Mat out = target.ReadPixels();
    ASSERT_EQ(out.size(), cv::Size(64, 32));
    const cv::Vec3b left = out.at<cv::Vec3b>(16, 10), right = out.at<cv::Vec3b>(16, 54);
    if (roll == 0.f) {
      EXPECT_EQ(left, cv::Vec3b(0, 0, 255));
      EXPECT_EQ(right, cv::Vec3b(255, 0, 0));
    } else {  // half a turn: the halves swap
      EXPECT_EQ(left, cv::Vec3b(255, 0, 0));
      EXPECT_EQ(right, cv::Vec3b(0, 0, 255));
    }
  }
  // Top row stays on top (no accidental vertical flip).
  frame.rowRange(0, 16).setTo(cv::Scalar(0, 255, 0));
  tex.Upload(frame);
  target.Bind();
  tex.Draw(0.f);
  target.Unbind();
  EXPECT_EQ(target.ReadPixels().at<cv::Vec3b>(4, 10), cv::Vec3b(0, 255, 0));
}

TEST_F(GlTest, LineRendererDrawsInClipSpace) {
  LineRenderer lines;
  lines.AddLine({-1, 0, 0}, {1, 0, 0}, {1.f, 1.f, 1.f, 1.f});  // horizontal through the centre
  lines.AddFloorGrid(2.0, 1.0, 2, {0, 0, 0, 1}, {0, 0, 0, 1});
  EXPECT_EQ(lines.segment_count(), 1u + 2 * 5);
  lines.Clear();
  lines.AddLine({-1, 0, 0}, {1, 0, 0}, {1.f, 1.f, 1.f, 1.f});
  RenderTarget target;
  target.Resize(33, 33);
  target.Bind();
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  lines.Draw(Eigen::Matrix4f::Identity());
  target.Unbind();
  const cv::Mat out = target.ReadPixels();
  int lit_rows = 0;
  for (int y = 0; y < out.rows; ++y) lit_rows += out.at<cv::Vec3b>(y, 16)[0] > 128;
  EXPECT_EQ(lit_rows, 1);
  EXPECT_GT(out.at<cv::Vec3b>(16, 16)[0] + out.at<cv::Vec3b>(15, 16)[0] +
                out.at<cv::Vec3b>(17, 16)[0],
            128);
  EXPECT_EQ(out.at<cv::Vec3b>(2, 2), cv::Vec3b(0, 0, 0));
}

}  // namespace
}  // namespace panopose::ui
