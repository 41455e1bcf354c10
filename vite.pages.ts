// The app's pages share one head and one header: each page names itself, and this plugin writes
// what they have in common (the meta tags, the icon, the style sheet; the title line and the
// navigation, the page's own entry in bold), so a new page is one entry in PAGES.
import { basename } from 'node:path';
import type { Plugin } from 'vite';

/** The app's pages, in the order the navigation lists them: file and link text. */
export const PAGES: ReadonlyArray<readonly [file: string, label: string]> = [
  ['index.html', 'hull'],
  ['terrain.html', 'terrain'],
  ['delaunay.html', 'Delaunay'],
];

const HEAD = `<meta charset="utf-8" />
    <meta name="viewport" content="width=device-width, initial-scale=1" />
    <script src="/coi.js"></script>
    <link rel="icon" href="/favicon.svg" type="image/svg+xml" />
    <link rel="stylesheet" href="./style.css" />`;

/** The header's title and navigation for the page `file`. */
export function nav(file: string): string {
  const links = PAGES.map(([f, label]) => (f === file ? `<b>${label}</b>` : `<a href="./${f}">${label}</a>`));
  return `<h1>ptri</h1>\n      <nav>${links.join(' · ')}</nav>`;
}

export const sharedPages: Plugin = {
  name: 'ptri-shared-pages',
  transformIndexHtml: {
    order: 'pre',
    handler(html, ctx) {
      const file = basename(ctx.filename);
      return html.replace('<!-- ptri:head -->', HEAD).replace('<!-- ptri:nav -->', nav(file));
    },
  },
};
