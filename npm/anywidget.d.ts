// Types of the anywidget front-end modules (inloop-widgets/anywidget/<widget>.mjs): the
// default export follows the anywidget contract.

/** The part of an anywidget model the modules use. */
export interface AnyModel {
  get(name: string): unknown;
  set(name: string, value: unknown): void;
  on(name: string, callback: (...args: unknown[]) => void): void;
  off(name?: string | null, callback?: ((...args: unknown[]) => void) | null): void;
  save_changes(): void;
}

/**
 * An anywidget module's default export: render resolves to its cleanup. The module has no
 * static import; inlined by a host, it loads the package from the `inloop_url` trait.
 */
export interface AnyWidgetModule {
  initialize(props: { model: AnyModel }): void;
  render(props: { model: AnyModel; el: HTMLElement }): Promise<() => void>;
}

declare const widget: AnyWidgetModule;
export default widget;
