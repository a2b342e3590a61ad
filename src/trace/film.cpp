#include "fieldray/trace/film.h"

#include <stdexcept>

namespace fieldray {

std::vector<float>& Film::add(const std::string& name, float fill) {
  if (has(name)) throw std::logic_error("film channel " + name + " added twice");
  channels_.emplace_back(name, std::vector<float>(pixelCount(), fill));
  return channels_.back().second;
}

const std::vector<float>* Film::find(const std::string& name) const {
  for (const auto& [n, values] : channels_)
    if (n == name) return &values;
  return nullptr;
}

std::vector<float>& Film::operator[](const std::string& name) {
  return const_cast<std::vector<float>&>(std::as_const(*this)[name]);
}

const std::vector<float>& Film::operator[](const std::string& name) const {
  const std::vector<float>* values = find(name);
  if (!values) throw std::logic_error("the film has no channel " + name);
  return *values;
}

}  // namespace fieldray
