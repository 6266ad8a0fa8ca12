#include "improve_batch.hpp"

#include <map>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "lab/experiment.hpp"
#include "lab/experiment_report.hpp"
#include "sim/rng.hpp"
#include "sim/scenario.hpp"

namespace sbs::sim {
namespace {

nlohmann::json batch_body(const improve_batch& b) {
  nlohmann::json tasks = nlohmann::json::array();
  for (const auto& t : b.tasks) tasks.push_back({t.candidate, t.situation, t.index});
  nlohmann::json physics = nlohmann::json::array();
  for (const auto& o : b.physics_overrides) physics.push_back({o.key, o.value});
  // The seed as a string: JSON readers in other tools lose 64-bit integers.
  return {{"rules_file", b.rules_file},
          {"candidates", b.texts},
          {"tasks", tasks},
          {"base_seed", std::to_string(b.base_seed)},
          {"time_limit_s", b.time_limit_s},
          {"scenario_dir", b.scenario_dir},
          {"physics", physics}};
}

}  // namespace

std::vector<std::optional<batch_outcome>> run_batch_shard(const improve_batch& b, unsigned jobs,
                                                          int shard_index, int shard_count) {
  std::vector<std::size_t> mine;
  for (std::size_t j = 0; j < b.tasks.size(); ++j)
    if (static_cast<int>(j % static_cast<std::size_t>(shard_count)) == shard_index) mine.push_back(j);
  // Scenarios are loaded before any thread starts (a bad file fails the batch at once).
  std::map<std::string, scenario> own;
  if (!b.loaded)
    for (std::size_t j : mine)
      if (!own.count(b.tasks[j].situation))
        own[b.tasks[j].situation] = load_task_scenario(b.scenario_dir, b.physics_overrides, b.tasks[j].situation);
  const auto& scenarios = b.loaded ? *b.loaded : own;
  std::vector<std::optional<batch_outcome>> out(b.tasks.size());
  parallel_for(mine.size(), jobs, [&](std::size_t i) {
    const auto& t = b.tasks[mine[i]];
    const auto& rules = *b.rules.at(static_cast<std::size_t>(t.candidate));
    auto r = run_trial(rules, scenarios.at(t.situation), t.situation, t.index, b.base_seed, b.time_limit_s, {}, true);
    out[mine[i]] = batch_outcome{r.success, r.success_s, r.seed, std::move(r.coverage)};
  });
  return out;
}

std::vector<batch_outcome> run_batch_local(const improve_batch& b, unsigned jobs) {
  auto slots = run_batch_shard(b, jobs, 0, 1);
  std::vector<batch_outcome> out;
  out.reserve(slots.size());
  for (auto& s : slots) out.push_back(std::move(*s));
  return out;
}

std::uint64_t batch_fingerprint(const improve_batch& b) { return fnv1a(batch_body(b).dump()); }

std::string batch_to_json(const improve_batch& b) {
  auto j = batch_body(b);
  j["format"] = "sbs-improve-batch";
  j["fingerprint"] = std::to_string(batch_fingerprint(b));
  return j.dump(1) + "\n";
}

improve_batch batch_from_json(const std::string& text, const std::string& file) {
  auto fail = [&](const std::string& what) { return experiment_error(fmt::format("{}: {}", file, what)); };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw fail(fmt::format("not JSON ({})", e.what()));
  }
  improve_batch b;
  try {
    if (!j.is_object() || j.value("format", "") != "sbs-improve-batch")
      throw fail("not a batch of sbs improve (\"format\": \"sbs-improve-batch\" missing)");
    b.rules_file = j.at("rules_file").get<std::string>();
    b.texts = j.at("candidates").get<std::vector<std::string>>();
    for (const auto& t : j.at("tasks")) {
      batch_task bt{t.at(0).get<int>(), t.at(1).get<std::string>(), t.at(2).get<int>()};
      if (bt.candidate < 0 || static_cast<std::size_t>(bt.candidate) >= b.texts.size() || bt.index < 0)
        throw fail(fmt::format("task {} names no candidate", t.dump()));
      b.tasks.push_back(std::move(bt));
    }
    b.base_seed = std::stoull(j.at("base_seed").get<std::string>());
    b.time_limit_s = j.at("time_limit_s").get<double>();
    b.scenario_dir = j.at("scenario_dir").get<std::string>();
    for (const auto& o : j.at("physics")) b.physics_overrides.push_back({o.at(0).get<std::string>(), o.at(1).get<std::string>()});
    if (j.at("fingerprint").get<std::string>() != std::to_string(batch_fingerprint(b)))
      throw fail("its fingerprint does not match its contents (an edited or truncated file)");
  } catch (const nlohmann::json::exception& e) {
    throw fail(fmt::format("bad batch ({})", e.what()));
  } catch (const std::logic_error& e) {  // stoull
    throw fail(fmt::format("bad base_seed ({})", e.what()));
  }
  for (std::size_t i = 0; i < b.texts.size(); ++i) {
    auto out = compile_source(b.texts[i], fmt::format("{} (candidate {})", b.rules_file, i));
    if (!out.rules)
      throw fail(fmt::format("candidate {} does not compile: {}", i,
                             out.diagnostics.empty() ? "" : out.diagnostics.front().message));
    b.rules.push_back(std::make_shared<const compiled_rules>(std::move(*out.rules)));
  }
  return b;
}

std::string outcomes_to_json(const improve_batch& b, const std::vector<std::optional<batch_outcome>>& outcomes,
                             int shard_index, int shard_count) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t j = 0; j < outcomes.size(); ++j) {
    if (!outcomes[j]) continue;
    const auto& o = *outcomes[j];
    list.push_back({{"task", j},
                    {"success", o.success},
                    {"success_s", o.success_s},
                    {"seed", std::to_string(o.seed)},
                    {"coverage", coverage_to_json(o.coverage)}});
  }
  nlohmann::json j = {{"format", "sbs-improve-outcomes"},
                      {"batch", std::to_string(batch_fingerprint(b))},
                      {"shard", {shard_index, shard_count}},
                      {"outcomes", list}};
  return j.dump() + "\n";
}

void outcomes_from_json(const std::string& text, const std::string& file, const improve_batch& b,
                        int shard_index, int shard_count, std::vector<std::optional<batch_outcome>>& into) {
  auto fail = [&](const std::string& what) { return experiment_error(fmt::format("{}: {}", file, what)); };
  try {
    auto j = nlohmann::json::parse(text);
    if (j.value("format", "") != "sbs-improve-outcomes") throw fail("not outcomes of sbs improve --run-batch");
    if (j.at("batch").get<std::string>() != std::to_string(batch_fingerprint(b)))
      throw fail("the outcomes of another batch (a stale file from an earlier search?)");
    if (j.at("shard").at(0).get<int>() != shard_index || j.at("shard").at(1).get<int>() != shard_count)
      throw fail(fmt::format("the outcomes of shard {}, not of shard {}/{}", j.at("shard").dump(), shard_index, shard_count));
    for (const auto& o : j.at("outcomes")) {
      const auto t = o.at("task").get<std::size_t>();
      if (t >= into.size() || static_cast<int>(t % static_cast<std::size_t>(shard_count)) != shard_index)
        throw fail(fmt::format("task {} is not this shard's", t));
      batch_outcome bo;
      bo.success = o.at("success").get<bool>();
      bo.success_s = o.at("success_s").get<double>();
      bo.seed = std::stoull(o.at("seed").get<std::string>());
      bo.coverage = coverage_from_json(o.at("coverage"), file);
      into[t] = std::move(bo);
    }
  } catch (const nlohmann::json::exception& e) {
    throw fail(fmt::format("bad outcomes ({})", e.what()));
  } catch (const coverage_error& e) {
    throw fail(e.what());
  } catch (const std::logic_error& e) {
    throw fail(fmt::format("bad seed ({})", e.what()));
  }
}

}  // namespace sbs::sim
