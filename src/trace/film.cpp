#include "fieldray/trace/film.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>

namespace fieldray {

std::vector<float>& Film::add(const std::string& name, float fill) {
  if (has(name)) throw std::logic_error("film channel " + name + " added twice");
  channels_.emplace_back(name, std::vector<float>(pixelCount(), fill));
  return channels_.back().second;
}

void Film::add(const std::vector<std::pair<std::string, float>>& channels) {
  for (std::size_t k = 0; k < channels.size(); ++k)
    if (has(channels[k].first) ||
        std::any_of(channels.begin(), channels.begin() + long(k),
                    [&](const auto& earlier) { return earlier.first == channels[k].first; }))
      throw std::logic_error("film channel " + channels[k].first + " added twice");
  const std::size_t first = channels_.size();
  for (const auto& channel : channels) channels_.emplace_back(channel.first, std::vector<float>());
  // One task a channel. On this VM a page's first touch costs 15–25 µs, and the five 1 MB
  // channels of a 512² emitter render, filled on one thread, were a quarter of its whole
  // process's page faults (perf record -e page-faults).
  tbb::parallel_for(std::size_t(0), channels.size(), [&](std::size_t k) {
    channels_[first + k].second.assign(pixelCount(), channels[k].second);
  });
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
