// The terrain view's three.js scene: one mesh (hillshade, flat shaded or wireframe), orbit
// controls, a frame drawn only on change. It runs where its canvas is: in the terrain worker
// (OffscreenCanvas: the meshes never cross to the page, and a slow GPU never holds it up) or in
// the page.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export interface MeshBuffers {
  positions: Float32Array;
  normals: Float32Array;
  colors: Float32Array;
  indices: Uint32Array;
}

export class TerrainScene {
  readonly renderer: THREE.WebGLRenderer;
  readonly controls: OrbitControls;
  private readonly scene = new THREE.Scene();
  private readonly camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
  private readonly geometry = new THREE.BufferGeometry();
  private readonly materials: Record<string, THREE.Material> = {
    shaded: new THREE.MeshStandardMaterial({ vertexColors: true, flatShading: true }),
    wireframe: new THREE.MeshBasicMaterial({ color: 0xdde6f0, wireframe: true }),
    hillshade: new THREE.MeshLambertMaterial({ vertexColors: true }),
  };
  private readonly mesh: THREE.Mesh<THREE.BufferGeometry, THREE.Material>;
  private dirty = true;
  /** The user has turned or moved the view: sizing no longer places the camera. */
  private moved = false;

  constructor(canvas: HTMLCanvasElement | OffscreenCanvas, element: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false });
    this.scene.background = new THREE.Color(0x15171c);
    this.camera.position.set(0, 1.05, 1.25);
    this.controls = new OrbitControls(this.camera, element);
    this.controls.enableDamping = true;
    this.controls.addEventListener('change', () => (this.dirty = true));
    this.controls.addEventListener('start', () => (this.moved = true));
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 1.0));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(-1, 2, 1);
    this.scene.add(sun);
    this.mesh = new THREE.Mesh(this.geometry, this.materials.hillshade);
    this.mesh.rotation.x = -Math.PI / 2;
    this.scene.add(this.mesh);
    this.renderer.setAnimationLoop(() => {
      if (this.controls.update() || this.dirty) {
        this.dirty = false;
        this.renderer.render(this.scene, this.camera);
      }
    });
  }

  setSize(w: number, h: number, dpr: number): void {
    if (!w || !h) return;
    this.renderer.setPixelRatio(Math.min(dpr, 2));
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    // the whole tile in view on a tall screen too: farther back as the view narrows
    if (!this.moved) this.camera.position.set(0, 1.05, 1.25).multiplyScalar(Math.max(1, 1.15 / this.camera.aspect));
    this.controls.update();
    this.dirty = true;
  }

  setLook(look: string): void {
    this.mesh.material = this.materials[look] ?? this.materials.hillshade;
    this.dirty = true;
  }

  setMesh(m: MeshBuffers): void {
    const g = this.geometry;
    g.setAttribute('position', new THREE.BufferAttribute(m.positions, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(m.normals, 3));
    g.setAttribute('color', new THREE.BufferAttribute(m.colors, 3));
    g.setIndex(new THREE.BufferAttribute(m.indices, 1));
    // the mesh spans [-0.5, 0.5] across: one sphere for every level
    g.boundingSphere = new THREE.Sphere(new THREE.Vector3(0, 0, 0), 1);
    this.dirty = true;
  }
}
