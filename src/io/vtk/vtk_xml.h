// VTK XML files (`.vtu`, `.vti`): the document (pugixml) and the decoding of its DataArrays,
// shared by the unstructured-grid and image-data readers. A DataArray is stored as
//  - ascii: whitespace-separated numbers;
//  - binary: base64 text inside the element;
//  - appended: bytes at `offset` in the <AppendedData> block, raw or base64.
// Binary and appended payloads start with a header of UInt32 or UInt64 words (the file's
// `header_type`): without a compressor, the byte count; with vtkZLibDataCompressor, the
// block count, the block size, the last block's size and each block's compressed size,
// followed by the zlib blocks. VTK base64-encodes the header and the data as separate
// streams, so the decoder accepts padding in the middle.
#pragma once

#include <pugixml.hpp>
#include <string>
#include <vector>

namespace fieldray::vtk_xml {

class Document {
 public:
  /// Loads `file`, checks the VTKFile element's `type` is `expectedType`.
  Document(const std::string& file, const std::string& jsonPath, const std::string& expectedType);

  /// The element under VTKFile named `expectedType` (UnstructuredGrid, ImageData).
  pugi::xml_node dataset() const { return dataset_; }

  /// The values of a DataArray, each tuple's magnitude (tuple_magnitude.h) or all its
  /// components, checked against the expected tuple count (bytes or numbers present).
  std::vector<double> values(const pugi::xml_node& dataArray, std::size_t tuples,
                             bool allComponents) const;

  [[noreturn]] void fail(const std::string& why) const;

 private:
  std::vector<unsigned char> payload(const pugi::xml_node& dataArray,
                                     const std::string& name) const;

  std::string file_, path_;
  pugi::xml_document doc_;
  pugi::xml_node dataset_;
  std::string appended_;  ///< the bytes after '_' in <AppendedData>
  bool appendedBase64_ = false;
  bool bigEndian_ = false;
  bool header64_ = false;
  bool zlib_ = false;
};

/// A child DataArray of `parent` by Name (empty: the first), or a null node.
pugi::xml_node findArray(const pugi::xml_node& parent, const std::string& name);

}  // namespace fieldray::vtk_xml
