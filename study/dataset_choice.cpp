// The dataset policy (study/dataset_file.hpp's resolve_dataset): apart from the JSON reader, which
// the fuzz targets build alone without the models.
#include "study/dataset_file.hpp"
#include "study/models.hpp"
#include "study/study_file.hpp"

namespace flexgrip::study {

blm::BlmModel resolve_dataset(const Study& study, const std::string& option, std::string& warning) {
  warning.clear();
  const std::string choice = option == "auto" ? std::string() : option;
  if (option == "auto" && study.dataset != DatasetChoice::automatic) {  // --dataset auto overrides the study's choice
    Study automatic = study;
    automatic.dataset = DatasetChoice::automatic;
    return resolve_dataset(automatic, "", warning);
  }
  const auto thesis_design = [&] { return design_differences(study, parse_study(default_study_text(), "<default>")); };
  if (choice == "regenerated" || (choice.empty() && study.dataset == DatasetChoice::regenerated)) return regenerate_blm(study);
  if (choice == "thesis" || (choice.empty() && study.dataset == DatasetChoice::thesis)) {
    const std::string diff = thesis_design();
    if (!diff.empty())
      warning = "dataset \"thesis\": the thesis's Appendix C matrices are used for a design that differs from the thesis gripper (" + diff +
                "); set dataset = \"auto\" or \"regenerated\" to linearise this design's PRBM";
    return load_dataset("thesis");
  }
  if (!choice.empty()) return load_dataset(choice);
  if (study.dataset == DatasetChoice::file) return load_dataset(study.dataset_path);
  return thesis_design().empty() ? load_dataset("thesis") : regenerate_blm(study);
}

}  // namespace flexgrip::study
