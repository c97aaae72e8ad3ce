// The check of an exercise (`halfway exercise check`, the window's --exercise): a learner's
// shader rendered on every case of the exercise and compared with the reference at the
// tolerances of docs/accuracy.md; when it fails, its images compared with the exercise's known
// mistakes (rendered once and cached on disk) to name the one it made.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/comparison.h"
#include "app/exercise/exercises.h"
#include "reference/probe.h"
#include "render/forward_shading.h"
#include "render/scene_resources.h"
#include "vk/context.h"

namespace halfway::app::exercise {

struct GradeOptions {
    int width = 640, height = 360;
    // Where the mistakes' images are kept between runs; empty: rendered at every check.
    std::filesystem::path cache;
    bool verbose = false; // on stderr: the cache's hits and what was rendered
    // Asked after each case is rendered: true ends the grade with Error(Timeout) (a frame of the
    // learner's shader ran past --timeout, and a window's check gives up on it).
    std::function<bool()> abandon;
};

// HALFWAY_CACHE_DIR, else $XDG_CACHE_HOME/halfway, else ~/.cache/halfway; empty without HOME.
std::filesystem::path defaultCacheDirectory();

struct CaseResult {
    const Case* spec = nullptr;
    reference::ErrorFigures figures;
    bool pass = false;
    image::Image8 display; // the learner's
    image::Image8 heatMap; // compare's --diff palette
    // Where the code error is worst, when there is one: the reference's terms there and the
    // learner's code.
    std::optional<reference::PixelProbe> worst;
    std::array<int, 3> learnerCode{};
};

struct Verdict {
    std::vector<CaseResult> cases;
    bool pass = false;
    // The known mistake whose images the learner's match on every case, and the largest code
    // difference from them; none when it passed or matched none.
    const Mistake* mistake = nullptr;
    int mistakeCodes = 0;
    // With no mistake matched: what differs at the worst pixel, in the lecture's terms.
    std::string hint;
};

class Grader {
  public:
    // Renders the reference of every case (once: a window grades save after save).
    Grader(const vk::Context& context, const Exercise& exercise, GradeOptions options = {});
    const Exercise& exercise() const { return exercise_; }
    const GradeOptions& options() const { return options_; }

    Verdict grade(const std::shared_ptr<const render::ForwardShading>& shading);

    // The lines `halfway exercise check` prints for `file`, and the JSON object of --json.
    std::vector<std::string> describe(const Verdict& verdict, const std::string& file) const;
    nlohmann::json json(const Verdict& verdict, const std::string& file) const;
    // Every case's heat map, one below the other.
    image::Image8 heatMaps(const Verdict& verdict) const;

  private:
    struct CaseData {
        ReferenceImage reference;
        scene::ResolvedOutput deviceOutput; // the view the learner's shader draws: its own
    };
    const image::Image8& mistakeImage(const Mistake& mistake, std::size_t c);
    image::Image8 render(const std::shared_ptr<const render::ForwardShading>& shading,
                         std::size_t c, image::ImageF* linear);
    std::string hintAt(const CaseResult& result, std::size_t c) const;
    // The cache file of a mistake's image of case `c`; empty without a cache.
    std::filesystem::path cacheFile(const Mistake& mistake, std::size_t c) const;
    // The display codes of case `c`'s reference envelope, its least and greatest per channel:
    // all a comparison of codes reads of it. It does not depend on the learner's shader, and on
    // a floor with maps it is most of a check's time: with a cache, the whole envelope is
    // worked out once and kept there (envelopeFile), and every check reads it.
    struct EnvelopeCodes {
        image::Image8 low, high;
    };
    const EnvelopeCodes& envelopeCodes(std::size_t c);
    std::filesystem::path envelopeFile(std::size_t c, const char* side) const;
    // The cache's image at `file`, of the check's size; none where it is missing, damaged or of
    // another size (the caller makes it again).
    std::optional<image::Image8> cachedImage(const std::filesystem::path& file) const;
    // Writes `image` to the cache at `file` (none without a cache); a failure is said with
    // --verbose only, as "the WHAT cache is not written".
    void keep(const std::filesystem::path& file, const image::Image8& image,
              const char* what) const;
    // The reference of case `c` with an envelope for comparing `display`'s codes: from the
    // cached codes, or (without a cache) worked out where `display` differs.
    reference::Result withEnvelope(std::size_t c, const image::Image8& display);

    const vk::Context& context_;
    const Exercise& exercise_;
    GradeOptions options_;
    reference::Tolerances tolerances_;
    render::SceneResourcesCache resources_; // the texture, uploaded once for every render
    // Every shading rendered with: the resources key pipelines by a shading's address, so a
    // shading must outlive them (another at a freed one's address would find its pipelines).
    std::vector<std::shared_ptr<const render::ForwardShading>> shadings_;
    std::vector<CaseData> cases_;
    // The mistakes' images, by mistake then case; loaded or rendered when first needed.
    std::vector<std::vector<std::optional<image::Image8>>> mistakes_;
    std::vector<std::optional<EnvelopeCodes>> envelopes_; // by case, when first needed
    // The cache's folder for this build, device, exercise version and size (empty: no cache),
    // and each mistake's source hashed.
    std::filesystem::path cacheFolder_;
    std::vector<std::uint64_t> sourceHashes_;
};

// The exercise's scene with the case applied, and its output settings, under the exercise's
// settings.
Prepared prepareCase(const Exercise& exercise, const Case& c);

} // namespace halfway::app::exercise
