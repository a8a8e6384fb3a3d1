// anywidget front end of <inloop-trainer>: traits lr, cheat, seed, panels, theme;
// written back: lr, cheat, seed and state ({ lr, cheat, seed }).
import { anywidget } from "./common.mjs";

export default anywidget("inloop-trainer", [
  { trait: "lr", attr: "lr", state: "lr", type: "number" },
  { trait: "cheat", attr: "cheat", state: "cheat", type: "string" },
  { trait: "seed", attr: "seed", state: "seed", type: "number" },
]);
