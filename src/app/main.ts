import 'katex/dist/katex.min.css';
import './styles.css';
import { LESSONS } from 'virtual:lessons';
import { startApp } from './app.ts';

startApp(LESSONS);
