// teleop-log: inspect, export and repair session recordings (MCAP) written by teleop_log.
//   teleop-log info FILE
//   teleop-log export FILE --channel NAME --csv [--out F] [--every N]
//   teleop-log recover FILE [--out F]
// Exit codes: 0 ok, 1 bad file (message on stderr), 2 bad arguments.
#include <CLI/CLI.hpp>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "log/csv.hpp"
#include "log/format.hpp"
#include "log/reader.hpp"
#include "runtime/process_signals.hpp"

namespace {

using namespace teleop::log;

struct BadArguments : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string default_output(const std::string& input, const std::string& suffix) {
  const std::string ext = ".mcap";
  std::string stem = input;
  if (stem.size() > ext.size() && stem.compare(stem.size() - ext.size(), ext.size(), ext) == 0) {
    stem.resize(stem.size() - ext.size());
  }
  return stem + suffix;
}

int info(const std::string& file) {
  Reader reader(file);
  const FileSummary& s = reader.summary();
  std::printf("file        %s\n", file.c_str());
  std::printf("size        %" PRIu64 " bytes\n", s.file_size);
  std::printf("library     %s\n", s.library.c_str());
  std::printf("format      %d%s\n", s.format_version,
              s.format_version < format::kVersion ? " (older: channels listed under today's names)" : "");
  std::printf("complete    %s\n", s.complete ? "yes" : "no");
  std::printf("summary     %s\n", s.has_summary ? (s.statistics_match ? "yes (statistics match)"
                                                                       : "yes (statistics DIFFER)")
                                                : "no");
  if (s.torn_tail) {
    // A recording killed between two flushes ends on a record boundary: no partial record,
    // but still no footer.
    std::printf("torn tail   yes at byte offset %" PRIu64 " (%" PRIu64
                " bytes of partial record after it; no footer: run `teleop-log recover`)\n",
                s.valid_end, s.file_size - s.valid_end);
  } else {
    std::printf("torn tail   no\n");
  }
  std::printf("messages    %" PRIu64 "\n", s.message_count);
  const double duration = s.message_count ? 1e-9 * static_cast<double>(s.end_time_ns - s.start_time_ns) : 0;
  std::printf("duration    %.6f s (log time %" PRIu64 " .. %" PRIu64 " ns)\n", duration,
              s.start_time_ns, s.end_time_ns);
  std::printf("chunks      %" PRIu64 "%s%s%s\n", s.chunk_count, s.chunk_count ? " (compression " : "",
              s.compression.c_str(), s.chunk_count ? ")" : "");
  std::printf("channels    %zu\n", s.channels.size());
  std::printf("  %4s  %-32s %-32s %-8s %10s\n", "id", "topic", "schema", "encoding", "messages");
  for (const auto& c : s.channels) {
    std::printf("  %4u  %-32s %-32s %-8s %10" PRIu64 "\n", c.id, c.topic.c_str(),
                c.schema_name.c_str(), c.message_encoding.c_str(), c.message_count);
    if (c.recorded_topic != c.topic) std::printf("        (recorded as %s)\n", c.recorded_topic.c_str());
  }
  return 0;
}

int export_csv(const std::string& file, const std::string& topic, const std::string& out_path,
               std::uint64_t every) {
  Reader reader(file);
  const FileSummary& s = reader.summary();
  const ChannelInfo* channel = nullptr;
  for (const auto& c : s.channels) {
    if (c.topic == topic) channel = &c;
  }
  if (!channel) {
    std::string known;
    for (const auto& c : s.channels) known += (known.empty() ? "" : ", ") + c.topic;
    throw std::runtime_error(file + ": no channel '" + topic + "' (channels: " + known + ")");
  }
  const std::string schema = channel->schema_name;
  std::FILE* out = stdout;
  if (!out_path.empty()) {
    out = std::fopen(out_path.c_str(), "w");
    if (!out) throw std::runtime_error(out_path + ": cannot open for writing: " + std::strerror(errno));
  }
  bool known = false;
  for_each_log_type([&](auto prototype) {
    using T = decltype(prototype);
    if (known || LogType<T>::kSchemaName != schema) return;
    known = true;
    std::fprintf(out, "log_time_ns,publish_time_ns,%s\n", csv_columns<T>().c_str());
    CsvValues row;
    std::uint64_t index = 0;
    reader.for_each<T>(topic, [&](const T& sample, const MessageView& m) {
      if (index++ % every != 0) return;
      row.line.clear();
      visit_fields(sample, row);
      std::fprintf(out, "%" PRIu64 ",%" PRIu64 "%s\n", m.log_time_ns, m.publish_time_ns, row.line.c_str());
    });
  });
  const bool write_error = std::ferror(out) != 0;
  if (out != stdout) std::fclose(out);
  if (!known) throw std::runtime_error(file + ": channel '" + topic + "' has schema '" + schema + "', which this tool cannot decode");
  if (write_error) throw std::runtime_error((out_path.empty() ? "stdout" : out_path) + ": write failed");
  return 0;
}

int recover_file(const std::string& file, std::string out_path) {
  if (out_path.empty()) out_path = default_output(file, ".recovered.mcap");
  if (out_path == file) throw BadArguments("recover: --out must differ from the input file");
  const RecoverResult r = recover(file, out_path);
  std::fprintf(stderr, "%s: %" PRIu64 " messages kept%s; wrote %s\n", file.c_str(), r.messages,
               r.was_torn ? (", torn tail at byte offset " + std::to_string(r.valid_end)).c_str()
                          : "",
               out_path.c_str());
  return 0;
}

// What the command line asks for (CLI11 fills it).
struct Request {
  std::string file, channel, out;
  bool csv = false;
  std::uint64_t every = 1;
};

void add_commands(CLI::App& app, Request& r) {
  app.require_subcommand(1);
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // given twice: the last wins
  CLI::App* info = app.add_subcommand("info", "channels, message counts, duration, compression, torn tail");
  info->add_option("FILE", r.file, "the recording (.mcap)")->required();
  CLI::App* exp = app.add_subcommand("export", "one channel's messages as CSV (stdout, or --out)");
  exp->add_option("FILE", r.file, "the recording (.mcap)")->required();
  exp->add_option("--channel", r.channel, "the channel to export")->type_name("NAME")->required();
  exp->add_flag("--csv", r.csv, "CSV output (the only format)")->required();
  exp->add_option("--out", r.out, "write there instead of stdout")->type_name("F");
  exp->add_option("--every", r.every, "every Nth message")
      ->type_name("N")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            const bool whole = !v.empty() && v.find_first_not_of("0123456789") == std::string::npos;
            return whole && v.find_first_not_of('0') != std::string::npos ? "" : "'" + v + "' must be a whole number >= 1";
          },
          ">= 1"));
  CLI::App* rec = app.add_subcommand("recover", "copy the valid messages of a torn file (default: FILE without .mcap + .recovered.mcap)");
  rec->add_option("FILE", r.file, "the recording (.mcap)")->required();
  rec->add_option("--out", r.out, "write there")->type_name("F");
}

int run(int argc, char** argv) {
  CLI::App app("Inspect, export and repair session recordings (MCAP).", "teleop-log");
  app.footer("exit codes: 0 ok, 1 bad file (message on stderr), 2 bad arguments");
  Request r;
  add_commands(app, r);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);  // the subcommand's when given
    return 0;
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-')
      throw BadArguments(std::string("unknown command '") + argv[1] + "' (info | export | recover)");
    const std::string where = app.get_subcommands().empty() ? "" : app.get_subcommands()[0]->get_name() + ": ";
    throw BadArguments(where + e.what() + " (see teleop-log [COMMAND] --help)");
  }
  const std::string command = app.get_subcommands()[0]->get_name();
  if (command == "info") return info(r.file);
  if (command == "export") return export_csv(r.file, r.channel, r.out, r.every);
  return recover_file(r.file, r.out);
}

}  // namespace

int main(int argc, char** argv) {
  teleop::runtime::ignore_sigpipe();
  try {
    return run(argc, argv);
  } catch (const BadArguments& e) {
    std::fprintf(stderr, "teleop-log: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop-log: %s\n", e.what());
    return 1;
  }
}
