// anywidget front end of <inloop-clinic>: traits sigma_hit, seed, row, panels, theme;
// written back: sigma_hit, seed and state ({ sigma, seed, shown }).
import { anywidget } from "./common.mjs";

export default anywidget("inloop-clinic", [
  { trait: "sigma_hit", attr: "sigma-hit", state: "sigma", type: "number" },
  { trait: "seed", attr: "seed", state: "seed", type: "number" },
  { trait: "row", attr: "row", type: "string" },
]);
