// The silhouette segmenter on photos drawn here: a checker print seen by a pinhole camera, with
// and without an upright cylinder, in shadow, washed out; and the mask files.
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "test_data.hpp"
#include "test_silhouette_synthetic.hpp"
#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"
#include "ttool/mesh/silhouette.hpp"

using namespace ttool;
using ttool::test::photograph;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Silhouette, ExpectedBoardMatchesTheDrawnPrint) {
  const auto scene = photograph(test::camera_looking_at_board(50.0, 30.0, 320.0), 0.0, 0.0, 255.0, 0.0);
  const auto volume = mesh::default_capture_volume(scene.board);
  const auto rays = mesh::trace_pixel_rays(scene.camera, scene.camera_from_world, volume);
  const auto expected = mesh::expected_board(scene.board, rays);
  cv::Mat gray;
  cv::cvtColor(scene.photo, gray, cv::COLOR_BGR2GRAY);
  // Inside the page (away from its edge, where the table mixes in), prediction and drawing agree.
  cv::Mat inner;
  cv::erode(expected.on_page, inner, cv::Mat(), cv::Point(-1, -1), 2);
  cv::Mat drawn;
  gray.convertTo(drawn, CV_32F, 1.0 / 255.0);
  const double mean_error = cv::mean(cv::abs(drawn - expected.luminance), inner)[0];
  EXPECT_LT(mean_error, 0.03) << "mean |drawn - expected| on the page, 0..1";
  EXPECT_GT(cv::countNonZero(inner), 10000);
  // The board centre is in the volume's projection, an image corner above the horizon is not on the page.
  EXPECT_EQ(expected.on_page.at<std::uint8_t>(0, 0), 0);
}

TEST(Silhouette, PhotometricFitFindsPaperAndInkLevels) {
  const auto scene = photograph(test::camera_looking_at_board(60.0, 0.0, 300.0), 0.0, 0.0, 200.0, 40.0);
  const auto volume = mesh::default_capture_volume(scene.board);
  const auto rays = mesh::trace_pixel_rays(scene.camera, scene.camera_from_world, volume);
  const auto expected = mesh::expected_board(scene.board, rays);
  cv::Mat gray;
  cv::cvtColor(scene.photo, gray, cv::COLOR_BGR2GRAY);
  const auto fit = mesh::fit_board_photometry(gray, expected, rays, {});
  EXPECT_GT(fit.explained_fraction, 0.95);
  EXPECT_NEAR(cv::mean(fit.contrast, expected.on_page)[0], 160.0, 3.0);
}

TEST(Silhouette, CylinderOnTheBoardIsSegmented) {
  for (const double elevation : {35.0, 65.0}) {
    const auto scene = photograph(test::camera_looking_at_board(elevation, 20.0, 300.0), 8.0, 70.0);
    const auto volume = mesh::default_capture_volume(scene.board);
    const auto silhouette = mesh::segment_silhouette(scene.photo, scene.camera, scene.camera_from_world, scene.board, volume);
    const double iou = test::iou(silhouette.mask, scene.truth);
    const double missed = cv::countNonZero((scene.truth > 0) & (silhouette.mask == 0)) / static_cast<double>(cv::countNonZero(scene.truth));
    std::cout << "elevation " << elevation << ": IoU " << iou << ", missed " << missed << ", confidence "
              << silhouette.confidence << "\n";
    // The cylinder is only about 30 x 80 px, so a one-pixel band round it is already ~8% of IoU.
    EXPECT_GT(iou, 0.82) << "elevation " << elevation;
    EXPECT_LT(missed, 0.05) << "elevation " << elevation;
    EXPECT_GT(silhouette.confidence, 0.3) << silhouette.note;
  }
}

TEST(Silhouette, AShadowOnThePrintIsBoardNotObject) {
  auto scene = photograph(test::camera_looking_at_board(60.0, 0.0, 300.0), 0.0, 0.0);
  // Halve the light over a band across the board: the print still shows through.
  const cv::Rect band(100, 90, 120, 40);
  cv::Mat region = scene.photo(band);
  region.convertTo(region, -1, 0.5);
  const auto volume = mesh::default_capture_volume(scene.board);
  const auto rays = mesh::trace_pixel_rays(scene.camera, scene.camera_from_world, volume);
  const auto expected = mesh::expected_board(scene.board, rays);
  cv::Mat gray;
  cv::cvtColor(scene.photo, gray, cv::COLOR_BGR2GRAY);
  const auto fit = mesh::fit_board_photometry(gray, expected, rays, {});
  const cv::Mat verdicts = mesh::board_verdicts(gray, expected, fit, {});
  const cv::Mat in_band = cv::Mat::zeros(gray.size(), CV_8UC1);
  in_band(band).setTo(255);
  // Where the shadowed print has texture (square edges) the correlation test calls it board.
  cv::Mat edges;
  cv::Laplacian(expected.luminance, edges, CV_32F);
  const cv::Mat textured = (cv::abs(edges) > 0.05) & in_band & expected.on_page;
  const double board_share = cv::countNonZero((verdicts == mesh::kBoard) & textured) / static_cast<double>(cv::countNonZero(textured));
  EXPECT_GT(board_share, 0.9);
  const auto silhouette = mesh::segment_silhouette(scene.photo, scene.camera, scene.camera_from_world, scene.board, volume);
  // Untextured shadowed paper is only "darker", so GrabCut may keep some of it (carving removes
  // plane-level blobs); measured 20% of the band.
  EXPECT_LT(cv::countNonZero(silhouette.mask & in_band), 0.25 * band.area());
}

TEST(Silhouette, AnEmptyBoardGivesNoMaskAndNoConfidence) {
  const auto scene = photograph(test::camera_looking_at_board(45.0, 60.0, 300.0), 0.0, 0.0);
  const auto volume = mesh::default_capture_volume(scene.board);
  const auto silhouette = mesh::segment_silhouette(scene.photo, scene.camera, scene.camera_from_world, scene.board, volume);
  EXPECT_LT(cv::countNonZero(silhouette.mask), 50);
  EXPECT_LT(silhouette.confidence, 0.2);
  EXPECT_FALSE(silhouette.note.empty());
}

TEST(Silhouette, AHiddenBoardGivesLowConfidence) {
  auto scene = photograph(test::camera_looking_at_board(50.0, 0.0, 300.0), 8.0, 70.0);
  // A sheet over the board: a flat grey photo the print cannot explain.
  scene.photo.setTo(cv::Scalar(128, 128, 128));
  cv::circle(scene.photo, cv::Point(160, 110), 20, cv::Scalar(40, 90, 160), cv::FILLED);
  const auto volume = mesh::default_capture_volume(scene.board);
  const auto silhouette = mesh::segment_silhouette(scene.photo, scene.camera, scene.camera_from_world, scene.board, volume);
  EXPECT_LT(silhouette.confidence, 0.2);
  EXPECT_FALSE(silhouette.note.empty());
}

TEST(Silhouette, TheSameInputsGiveTheSameMask) {
  const auto scene = photograph(test::camera_looking_at_board(40.0, 10.0, 300.0), 8.0, 70.0);
  const auto volume = mesh::default_capture_volume(scene.board);
  const auto a = mesh::segment_silhouette(scene.photo, scene.camera, scene.camera_from_world, scene.board, volume);
  const auto b = mesh::segment_silhouette(scene.photo, scene.camera, scene.camera_from_world, scene.board, volume);
  EXPECT_EQ(cv::countNonZero(a.mask != b.mask), 0);
  EXPECT_EQ(a.confidence, b.confidence);
}

TEST(Silhouette, SeveralViewsAreBoundedByEachOther) {
  std::vector<mesh::SilhouetteView> views;
  std::vector<cv::Mat> truths;
  mesh::BoardAppearance board;
  for (int i = 0; i < 6; ++i) {
    const auto scene = photograph(test::camera_looking_at_board(i % 2 ? 60.0 : 35.0, 60.0 * i, 300.0), 8.0, 70.0);
    views.push_back({scene.photo, scene.camera, scene.camera_from_world});
    truths.push_back(scene.truth);
    board = scene.board;
  }
  const auto silhouettes = mesh::segment_silhouettes(views, board, mesh::default_capture_volume(board));
  ASSERT_EQ(silhouettes.size(), views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    ASSERT_GT(cv::countNonZero(truths[i]), 500) << "view " << i << " must see the cylinder";
    const double iou = test::iou(silhouettes[i].mask, truths[i]);
    const double missed = cv::countNonZero((truths[i] > 0) & (silhouettes[i].mask == 0)) / static_cast<double>(cv::countNonZero(truths[i]));
    std::cout << "view " << i << ": IoU " << iou << ", missed " << missed << ", confidence " << silhouettes[i].confidence << "\n";
    EXPECT_GT(iou, 0.8) << "view " << i;
    EXPECT_LT(missed, 0.05) << "view " << i;
  }
}

TEST(Silhouette, AShadowOnPlainPaperIsToldFromTheObjectByTheOtherViews) {
  // A shadow beside the cylinder, over white squares whose middles have no print for the texture
  // test: one view calls it only "darker"; the other views see the same board points alike.
  const Eigen::AlignedBox2d shadow(Eigen::Vector2d(72.0, 62.0), Eigen::Vector2d(118.0, 118.0));
  std::vector<mesh::SilhouetteView> views;
  std::vector<cv::Mat> truths, shadowed;
  mesh::BoardAppearance board;
  for (int i = 0; i < 6; ++i) {
    const auto camera = test::camera_looking_at_board(i % 2 ? 60.0 : 35.0, 60.0 * i, 300.0);
    const auto scene = photograph(camera, 8.0, 70.0, 230.0, 30.0, {60, 110, 150}, shadow, 0.5);
    const auto lit = photograph(camera, 8.0, 70.0);
    views.push_back({scene.photo, scene.camera, scene.camera_from_world});
    truths.push_back(scene.truth);
    cv::Mat differs;
    cv::absdiff(scene.photo, lit.photo, differs);
    cv::cvtColor(differs, differs, cv::COLOR_BGR2GRAY);
    shadowed.push_back((differs > 20) & (scene.truth == 0));
    board = scene.board;
  }
  const auto silhouettes = mesh::segment_silhouettes(views, board, mesh::default_capture_volume(board));
  double kept = 0.0, shadow_pixels = 0.0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    kept += cv::countNonZero(silhouettes[i].mask & shadowed[i]);
    shadow_pixels += cv::countNonZero(shadowed[i]);
    const double missed = cv::countNonZero((truths[i] > 0) & (silhouettes[i].mask == 0)) / static_cast<double>(cv::countNonZero(truths[i]));
    EXPECT_LT(missed, 0.05) << "view " << i;
  }
  ASSERT_GT(shadow_pixels, 3000.0) << "the views must see the shadow";
  std::cout << "shadow pixels kept in the masks: " << kept / shadow_pixels << " of " << shadow_pixels << "\n";
  // Measured 0.025 (0.34 when "darker" paper was only probable object).
  EXPECT_LT(kept / shadow_pixels, 0.08);
}

// A table whose colour is within the table test's tolerance of all of the cylinder's (the
// tolerance raised to 45 levels so that the whole shaded cylinder matches, as a steel face can
// match a grey table): where a low view sees the cylinder beyond the page, the table test alone
// calls it table, and only the views that see the same space against the print keep it
// (object_support).
double missed_beyond_the_page(int support_min_views, std::size_t& pixels, const cv::Vec3b& table = {130, 120, 140},
                              double tolerance = 45.0, bool learn_table_colours = true, double radius_mm = 8.0,
                              const cv::Scalar& uniform_tool = cv::Scalar(-1, -1, -1)) {
  std::vector<mesh::SilhouetteView> views;
  std::vector<cv::Mat> beyond_page;
  mesh::BoardAppearance board;
  for (int i = 0; i < 12; ++i) {
    const auto camera = test::camera_looking_at_board(i % 2 ? 65.0 : 30.0, 30.0 * i, 300.0);
    auto scene = photograph(camera, radius_mm, radius_mm > 10.0 ? 100.0 : 70.0, 230.0, 30.0, table);
    if (uniform_tool[0] >= 0) scene.photo.setTo(uniform_tool, scene.truth);
    const auto bare = photograph(camera, 0.0, 0.0, 230.0, 30.0, table);
    views.push_back({scene.photo, scene.camera, scene.camera_from_world});
    // The cylinder's pixels in front of the table, not the page: where the bare photo shows the table.
    cv::Mat on_table;
    cv::inRange(bare.photo, cv::Scalar(table[0], table[1], table[2]), cv::Scalar(table[0], table[1], table[2]), on_table);
    beyond_page.push_back(scene.truth & on_table);
    board = scene.board;
  }
  mesh::SilhouetteOptions options;
  options.table_colour_tolerance = tolerance;
  options.support_min_views = support_min_views;
  options.learn_table_colours = learn_table_colours;
  const auto silhouettes = mesh::segment_silhouettes(views, board, mesh::default_capture_volume(board), options);
  double missed = 0.0;
  pixels = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    missed += cv::countNonZero(beyond_page[i] & (silhouettes[i].mask == 0));
    pixels += static_cast<std::size_t>(cv::countNonZero(beyond_page[i]));
  }
  return missed / static_cast<double>(std::max<std::size_t>(pixels, 1));
}

TEST(Silhouette, AToolOfTheTablesColourIsKeptBeyondThePageByTheViewsThatSeeItOnThePage) {
  std::size_t pixels = 0;
  // The table's colours are off in the run without: the cylinder's darker half is far enough from
  // this table's colour for them to keep it (0.40 missed with them, support off).
  const double without = missed_beyond_the_page(0, pixels, {130, 120, 140}, 45.0, false);
  const double with = missed_beyond_the_page(mesh::SilhouetteOptions{}.support_min_views, pixels);
  std::cout << "cylinder pixels beyond the page missed: " << with << " with the page-seen support, " << without
            << " without, of " << pixels << "\n";
  ASSERT_GT(pixels, 2000u) << "the low views must see the cylinder against the table";
  // Measured: 0.0099 with, 0.94 without (0.20 with support_min_views 3: more space above the
  // cylinder is supported by the high views alone, and GrabCut then takes table colours as object).
  EXPECT_GT(without, 0.3) << "the table test alone must lose the cylinder, else this test proves nothing";
  EXPECT_LT(with, 0.1);
}

// A wide tool of one uniform grey (a saw blade's face) before a lighter table, without the
// page-seen support: the nearest views look at the table point behind the tool through the tool
// too, see the same grey, and the table test calls it table. The table's own colours, seen where
// nothing can stand, refuse the match.
TEST(Silhouette, ViewsThatAgreeThroughTheToolAreNotTheTable) {
  const cv::Vec3b table(200, 195, 190);
  const cv::Scalar grey(150, 150, 150);
  const double tolerance = mesh::SilhouetteOptions{}.table_colour_tolerance;
  std::size_t pixels = 0;
  const double without = missed_beyond_the_page(0, pixels, table, tolerance, false, 45.0, grey);
  const double with = missed_beyond_the_page(0, pixels, table, tolerance, true, 45.0, grey);
  std::cout << "cylinder pixels beyond the page missed: " << with << " with the table's colours, " << without
            << " without, of " << pixels << "\n";
  ASSERT_GT(pixels, 2000u) << "the low views must see the cylinder against the table";
  // Measured: 0.0024 with, 1.0 without.
  EXPECT_GT(without, 0.3) << "the views must agree through the cylinder, else this test proves nothing";
  EXPECT_LT(with, 0.1);
}

// A flight edge of an auger seen beyond the page: a strip the table test found blocked, between
// table pixels, inside the multi-view bound. Wide enough, its middle is definite object, so
// GrabCut's colour models cannot give it to a table of the same colour.
int definite_object_in_strip(int strip_px, int margin_px) {
  const int rows = 40, cols = 41;
  cv::Mat verdicts(rows, cols, CV_8UC1, cv::Scalar(mesh::kTable));
  const int first = (cols - strip_px) / 2;
  verdicts(cv::Rect(first, 0, strip_px, rows)).setTo(mesh::kOffPage);
  mesh::PixelRays rays;
  rays.in_volume = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(255));
  rays.board_xy = cv::Mat(rows, cols, CV_32FC2, cv::Scalar(0, 0));
  const cv::Mat bound(rows, cols, CV_8UC1, cv::Scalar(255));
  mesh::SilhouetteOptions options;
  options.table_margin_px = margin_px;
  const cv::Mat seeds = mesh::silhouette_seeds(verdicts, rays, options, bound);
  return cv::countNonZero(seeds == cv::GC_FGD);
}

TEST(Silhouette, ANarrowStripThatBlocksTheTableIsDefiniteObjectInItsMiddle) {
  // 2 px margin: of a 5 px strip the middle column (3 px from the table on both sides) is definite.
  EXPECT_EQ(definite_object_in_strip(5, 2), 40);
  EXPECT_EQ(definite_object_in_strip(7, 2), 3 * 40);
  EXPECT_EQ(definite_object_in_strip(3, 2), 0) << "a 3 px strip stays with GrabCut: its pixels touch the table";
  // A 3 px margin (before session 15 it also came with a 1 px erosion) leaves a 5 px strip to GrabCut.
  EXPECT_EQ(definite_object_in_strip(7, 3), 40);
  EXPECT_EQ(definite_object_in_strip(5, 3), 0);
}

// Beside the mask, background that unpatterned print vouches for by its colour alone (a dark tool
// over black ink reads as ink) is doubtful; a patterned window, a pixel far from the mask, one the
// mask covers and one outside the volume are not.
TEST(Silhouette, BackgroundOnlyItsColourDecidedIsDoubtfulNearTheMask) {
  const cv::Size size(200, 100);
  mesh::ExpectedBoard expected;
  expected.luminance = cv::Mat::zeros(size, CV_32FC1);  // left half: solid ink
  for (int y = 0; y < size.height; ++y) {
    for (int x = 100; x < size.width; ++x) expected.luminance.at<float>(y, x) = ((x / 2 + y / 2) % 2) ? 1.0f : 0.0f;
  }
  expected.on_page = cv::Mat(size, CV_8UC1, cv::Scalar(255));
  mesh::PixelRays rays;
  rays.in_volume = cv::Mat(size, CV_8UC1, cv::Scalar(255));
  rays.in_volume(cv::Rect(0, 90, 200, 10)).setTo(0);
  cv::Mat verdicts(size, CV_8UC1, cv::Scalar(mesh::kBoard));
  verdicts.at<std::uint8_t>(50, 10) = mesh::kUndecided;  // far from the mask
  verdicts.at<std::uint8_t>(20, 90) = mesh::kUndecided;
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  mask(cv::Rect(80, 10, 40, 80)).setTo(255);  // across both halves
  mesh::SilhouetteOptions options;
  options.doubt_band_px = 12;
  const cv::Mat doubt = mesh::doubtful_background(mask, verdicts, expected, rays, options);

  EXPECT_EQ(doubt.at<std::uint8_t>(50, 75), 255) << "ink 5 px left of the mask";
  EXPECT_EQ(doubt.at<std::uint8_t>(50, 69), 255) << "ink 11 px left of the mask";
  EXPECT_EQ(doubt.at<std::uint8_t>(50, 66), 0) << "ink 14 px from the mask, beyond the band";
  EXPECT_EQ(doubt.at<std::uint8_t>(50, 10), 0) << "undecided but far from the mask";
  EXPECT_EQ(doubt.at<std::uint8_t>(50, 125), 0) << "board by the pattern";
  EXPECT_EQ(doubt.at<std::uint8_t>(50, 100), 0) << "inside the mask";
  EXPECT_EQ(doubt.at<std::uint8_t>(92, 75), 0) << "outside the volume";
  EXPECT_EQ(doubt.at<std::uint8_t>(5, 90), 255) << "ink above the mask";
  const cv::Mat right = doubt(cv::Rect(104, 0, 96, 100));
  EXPECT_EQ(cv::countNonZero(right), 0) << "no doubt where the print is patterned";
  options.doubt_band_px = 0;
  EXPECT_EQ(cv::countNonZero(mesh::doubtful_background(mask, verdicts, expected, rays, options)), 0);
}

TEST(Silhouette, WrongPhotoSizeIsRefused) {
  const auto scene = photograph(test::camera_looking_at_board(40.0, 10.0, 300.0), 0.0, 0.0);
  cv::Mat small;
  cv::resize(scene.photo, small, cv::Size(160, 120));
  const std::string message = error_of([&] {
    mesh::segment_silhouette(small, scene.camera, scene.camera_from_world, scene.board, mesh::default_capture_volume(scene.board));
  });
  EXPECT_NE(message.find("160x120"), std::string::npos) << message;
}

TEST(Silhouette, DefaultVolumeIsTheColumnAboveThePage) {
  const auto board = test::checker_board();
  const auto volume = mesh::default_capture_volume(board, 200.0);
  EXPECT_DOUBLE_EQ(volume.box_mm.min().x(), -8.0);
  EXPECT_DOUBLE_EQ(volume.box_mm.max().y(), 168.0);
  EXPECT_DOUBLE_EQ(volume.box_mm.min().z(), -200.0);
  EXPECT_LT(volume.box_mm.max().z(), 0.0);
}

TEST(SilhouetteFiles, UserMaskIsThresholdedAndChecked) {
  const auto dir = test::scratch_dir("silhouette_user_mask");
  const Camera camera = Camera::pinhole(64, 48, 60.0, 60.0, 31.5, 23.5);
  cv::Mat mask(48, 64, CV_8UC3, cv::Scalar(0, 0, 0));
  mask(cv::Rect(10, 10, 20, 20)).setTo(cv::Scalar(200, 200, 200));
  mask(cv::Rect(40, 10, 5, 5)).setTo(cv::Scalar(100, 100, 100));  // below the threshold
  cv::imwrite((dir / "ok.png").string(), mask);
  const cv::Mat read = mesh::read_user_mask(dir / "ok.png", camera);
  EXPECT_EQ(read.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(read), 400);

  cv::imwrite((dir / "small.png").string(), cv::Mat(24, 32, CV_8UC1, cv::Scalar(255)));
  const std::string size = error_of([&] { mesh::read_user_mask(dir / "small.png", camera); });
  EXPECT_NE(size.find("small.png"), std::string::npos) << size;
  EXPECT_NE(size.find("32x24"), std::string::npos) << size;
  const std::string missing = error_of([&] { mesh::read_user_mask(dir / "none.png", camera); });
  EXPECT_NE(missing.find("none.png"), std::string::npos) << missing;
  write_file_atomic(dir / "text.png", "not an image");
  const std::string corrupt = error_of([&] { mesh::read_user_mask(dir / "text.png", camera); });
  EXPECT_NE(corrupt.find("text.png"), std::string::npos) << corrupt;
  cv::imwrite((dir / "deep.png").string(), cv::Mat(48, 64, CV_16UC1, cv::Scalar(1000)));
  const std::string deep = error_of([&] { mesh::read_user_mask(dir / "deep.png", camera); });
  EXPECT_NE(deep.find("8-bit"), std::string::npos) << deep;
}

TEST(SilhouetteFiles, MasksAndConfidencesAreWrittenIdentically) {
  const auto dir = test::scratch_dir("silhouette_files");
  mesh::Silhouette s;
  s.mask = cv::Mat::zeros(48, 64, CV_8UC1);
  s.mask(cv::Rect(5, 5, 10, 10)).setTo(255);
  s.confidence = 0.87654;
  mesh::Silhouette low = s;
  low.confidence = 0.1;
  low.note = "Low for a reason.";
  mesh::write_silhouettes(dir / "a", {"000000.jpg", "sub/000001.jpg"}, {s, low});
  mesh::write_silhouettes(dir / "b", {"000000.jpg", "sub/000001.jpg"}, {s, low});
  EXPECT_EQ(read_file(dir / "a" / "silhouettes.json"), read_file(dir / "b" / "silhouettes.json"));
  EXPECT_EQ(read_file(dir / "a" / "sub" / "000001.jpg.png"), read_file(dir / "b" / "sub" / "000001.jpg.png"));
  const auto json = nlohmann::json::parse(read_file(dir / "a" / "silhouettes.json"));
  EXPECT_EQ(json.at("format"), "ttool-silhouettes");
  EXPECT_DOUBLE_EQ(json.at("images").at(0).at("confidence").get<double>(), 0.8765);
  EXPECT_EQ(json.at("images").at(1).at("mask"), "sub/000001.jpg.png");
  EXPECT_EQ(json.at("images").at(1).at("mask_pixels"), 100);
  const cv::Mat back = cv::imread((dir / "a" / "000000.jpg.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::countNonZero(back != s.mask), 0);
  const std::string mismatch = error_of([&] { mesh::write_silhouettes(dir / "c", {"x"}, {s, low}); });
  EXPECT_NE(mismatch.find("1 image names for 2"), std::string::npos) << mismatch;
}
