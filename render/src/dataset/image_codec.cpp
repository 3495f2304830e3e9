#include "image_codec.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>

#include "ttool/core/error.hpp"

namespace ttool::render::dataset {

std::string encode_image8(const Image8& image, const std::filesystem::path& name, int jpeg_quality) {
  std::string ext = name.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const bool jpeg = ext == ".jpg" || ext == ".jpeg";
  if (!jpeg && ext != ".png") {
    throw Error("cannot write an 8-bit image as '" + ext + "' (" + name.string() + "); use .png or .jpg.");
  }
  if (image.width < 1 || image.height < 1 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * image.channels) {
    throw Error("the pixels for " + name.string() + " do not fill a " + std::to_string(image.width) + "×" +
                std::to_string(image.height) + " image; pass complete pixels.");
  }
  OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
  if (image.channels == 3) spec.attribute("oiio:ColorSpace", "sRGB");
  if (jpeg) spec.attribute("Compression", "jpeg:" + std::to_string(std::clamp(jpeg_quality, 1, 100)));
  auto out = OIIO::ImageOutput::create(jpeg ? "jpeg" : "png");
  if (!out) throw Error("OpenImageIO cannot write " + ext + " files, needed for " + name.string() + "; install its plugin.");
  OIIO::Filesystem::IOVecOutput memory;
  out->set_ioproxy(&memory);
  if (!out->open(name.filename().string(), spec) || !out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data()) ||
      !out->close()) {
    throw Error("cannot encode " + name.string() + " (" + out->geterror() + "); check the image size.");
  }
  const auto& bytes = memory.buffer();
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

Image8 decode_image8(const std::filesystem::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw Error("cannot read the image " + path.string() + " (" + OIIO::geterror() + "); rewrite it.");
  const OIIO::ImageSpec& spec = in->spec();
  Image8 image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height * image.channels);
  if (!in->read_image(0, 0, 0, image.channels, OIIO::TypeDesc::UINT8, image.pixels.data())) {
    throw Error("cannot decode the image " + path.string() + " (" + in->geterror() + "); rewrite it.");
  }
  in->close();
  return image;
}

}  // namespace ttool::render::dataset
