// The Save tab.

export async function mount(panel) {
  panel.innerHTML = '<h2>Save</h2>';
}
